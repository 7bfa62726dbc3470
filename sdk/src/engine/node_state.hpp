#pragma once
// What changes while a graph runs, per node, shared by both schedulers: the node object,
// its ports' packets and counters, and the ProcessContext it sees. Scheduler-specific
// state (busy flags, mutexes, run states) lives in the schedulers. In realtime mode a
// node's NodeState is guarded by that node's mutex (RealtimeScheduler::lock_node).

#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "engine/graph.hpp"
#include "mcdt/engine.hpp"
#include "mcdt/node.hpp"

namespace mcdt::engine_detail {

struct InputState {
  PacketRing ring;
  bool unread = false;         ///< latest/feedback: the slot holds a packet no run has seen
  bool stale_counted = false;  ///< feedback: this slot's packet was already counted stale
  std::uint64_t received = 0, dropped = 0, stale = 0;
  std::vector<Engine::Subscriber> subscribers;  ///< packets as delivered
};

/// did_not_run() reasons of one node, counted by text. At most kKept distinct texts;
/// later new texts are counted together as kOther, so a reason that embeds a number
/// cannot grow the table.
class ReasonCounter {
 public:
  static constexpr std::size_t kKept = 16;
  static constexpr std::string_view kOther = "(other reasons)";
  void add(const std::string& reason);
  /// The `top` most frequent, most frequent first (ties: first seen first).
  std::vector<ReasonCount> top(std::size_t top) const;

 private:
  std::vector<ReasonCount> counts_;
  std::uint64_t other_ = 0;
};

struct OutItem {
  std::uint32_t port = 0;
  TimeNs delay = 0;
  Packet packet;
};

/// The engine's ProcessContext: one per node, reused by every run (a node never runs
/// concurrently with itself), buffers preallocated.
class Context final : public ProcessContext {
 public:
  Context(const NodeDef& def, std::mt19937_64& rng, bool realtime);

  TimeNs now() const override;
  const Stamp& stamp() const override { return stamp_; }
  bool is_tick() const override { return tick_; }
  Packet input(std::string_view port) const override { return input_ref(port); }
  void emit_packet(std::string_view port, Packet packet) override;
  void emit_packet_after(std::string_view port, Packet packet, TimeNs delay) override;
  Status did_not_run(const std::string& reason) override;
  void set_service_time(TimeNs t) override {
    service_override_ = t < 0 ? 0 : t;
    has_override_ = true;
  }
  void end_of_stream() override { eos_ = true; }
  std::mt19937_64& rng() override { return rng_; }

  // --- engine side ---
  void begin(TimeNs now, bool tick);
  void set_stamp(const Stamp& s) { stamp_ = s; }
  void release_inputs() {
    for (auto& p : in) p = Packet();
  }
  /// The first misuse of this run (undeclared port, wrong type), "" when none.
  const std::string& misuse() const { return misuse_; }
  bool said_did_not_run() const { return dnr_; }
  const std::string& did_not_run_reason() const { return dnr_reason_; }
  bool ended_stream() const { return eos_; }
  /// This run's service time: set_service_time() if called, else the node's.
  TimeNs service_time(TimeNs declared) const { return has_override_ ? service_override_ : declared; }

  std::vector<Packet> in;    ///< this run's visible packet per input port
  std::vector<OutItem> out;  ///< emitted this run, dispatched at completion

 protected:
  const Packet& input_ref(std::string_view port) const override;

 private:
  void add_output(std::string_view port, Packet packet, TimeNs delay);
  void report(std::string text) const {
    if (misuse_.empty()) misuse_ = std::move(text);
  }

  const NodeDef& def_;
  std::mt19937_64& rng_;
  const bool realtime_;
  Stamp stamp_{};
  TimeNs now_ = 0;
  bool tick_ = false, dnr_ = false, eos_ = false, has_override_ = false;
  TimeNs service_override_ = 0;
  std::string dnr_reason_;
  mutable std::string misuse_;
};

struct NodeState {
  explicit NodeState(const NodeDef& d) : def(d) {}
  const NodeDef& def;
  NodeInstance instance;
  NodeContext context;
  std::mt19937_64 rng;
  std::vector<InputState> inputs;
  std::vector<std::vector<Engine::Subscriber>> output_subscribers;
  std::unique_ptr<Context> ctx;
  bool opened = false;
  bool ended = false;  ///< end_of_stream() called
  bool pending_tick = false;
  std::uint64_t pending_tick_k = 0;
  std::uint64_t runs = 0, dnr = 0, errors = 0, emitted = 0;
  std::uint64_t arrivals = 0;  ///< arrival order across this node's ports
  ReasonCounter reasons;
};

}  // namespace mcdt::engine_detail
