#pragma once
/// \file
/// Node: the unit of computation. A plugin implements open() / process() / close().
///
/// The engine guarantees: open() once before any process(); process() never runs
/// concurrently for one node; close() once after the last process(). Errors come back as
/// a Status; exceptions are caught inside the plugin (see plugin.hpp) and converted into a
/// Status naming the node, so they never cross the plugin boundary.
///
/// \code
///   class Gain : public mcdt::Node {
///    public:
///     static mcdt::NodeDescriptor describe();          // ports and parameters
///     mcdt::Status open(const mcdt::Params& p, const mcdt::NodeContext&) override {
///       gain_ = p.get<double>("gain");
///       return mcdt::OkStatus();
///     }
///     mcdt::Status process(mcdt::ProcessContext& ctx) override {
///       const auto* in = ctx.get<mcdt::Scalar>("in");
///       if (!in) return ctx.did_not_run("no input");
///       ctx.emit("out", mcdt::Scalar{in->value * gain_});
///       return mcdt::OkStatus();
///     }
///    private:
///     double gain_ = 1.0;
///   };
/// \endcode

#include <cstdint>
#include <random>
#include <string>

#include "mcdt/packet.hpp"
#include "mcdt/params.hpp"
#include "mcdt/stamp.hpp"
#include "mcdt/status.hpp"

namespace mcdt {

/// What a node knows about itself when it is opened.
struct NodeContext {
  std::string node_name;       ///< fully qualified, e.g. "mav1/detector"
  std::string type_name;       ///< the plugin node type, e.g. "sim_ssd"
  std::uint32_t robot_id = 0;  ///< robot this node belongs to (0 = world / none)
  std::uint64_t seed = 0;      ///< per-node seed derived from the run seed and the node name
  bool deterministic = true;   ///< true under the simulated clock
};

/// The engine's side of one process() call: inputs of this run, outputs, time.
class ProcessContext {
 public:
  virtual ~ProcessContext() = default;

  /// Current time: simulated in deterministic mode, steady clock in realtime mode.
  virtual TimeNs now() const = 0;

  /// Stamp of the packet that triggered this run; for a clock tick of a source, a fresh
  /// stamp {now, tick count, robot id}.
  virtual const Stamp& stamp() const = 0;

  /// True when this run was started by the node's clock (tick_hz) rather than a packet.
  virtual bool is_tick() const = 0;

  /// The packet on input `port` for this run, or an empty Packet when none is available
  /// (never arrived, consumed, or older than the port's staleness bound).
  virtual Packet input(const std::string& port) const = 0;

  /// Typed input; nullptr when absent or of another type.
  template <class T>
  const T* get(const std::string& port) const {
    // Keep the packet alive in the context's slot: input() returns a copy of a slot that
    // lives for the whole process() call.
    return input_ref(port).get<T>();
  }

  /// Publishes a packet on output `port`. Unknown ports are reported as an error at the
  /// end of the run.
  virtual void emit_packet(const std::string& port, Packet packet) = 0;

  /// Publishes a value with this run's stamp (or an explicit one).
  template <class T>
  void emit(const std::string& port, T value) {
    emit_packet(port, make_packet(std::move(value), stamp()));
  }
  template <class T>
  void emit(const std::string& port, T value, const Stamp& s) {
    emit_packet(port, make_packet(std::move(value), s));
  }

  /// Publishes a packet that reaches consumers `delay` after the end of this run (a
  /// transport's latency). Deterministic mode schedules it on the simulated clock.
  virtual void emit_packet_after(const std::string& port, Packet packet, TimeNs delay) = 0;

  /// Marks this call as "did not run on this frame" (distinct from "ran and found
  /// nothing"). Counted per node; returns OkStatus() so a node can `return ctx.did_not_run(...)`.
  virtual Status did_not_run(const std::string& reason) = 0;

  /// Deterministic mode: this run takes `t` of simulated time (overrides the node's
  /// declared service_time for this run). Outputs appear when the time has passed.
  virtual void set_service_time(TimeNs t) = 0;

  /// A source says it has nothing more to produce (end of a file, end of a scenario).
  virtual void end_of_stream() = 0;

  /// A per-node random generator seeded from the run seed: the same YAML and seed give
  /// the same draws on any machine.
  virtual std::mt19937_64& rng() = 0;

 protected:
  virtual const Packet& input_ref(const std::string& port) const = 0;
};

class Node {
 public:
  virtual ~Node() = default;

  /// Called once with validated parameters (defaults filled in, ranges checked).
  virtual Status open(const Params& params, const NodeContext& context) {
    (void)params;
    (void)context;
    return OkStatus();
  }

  /// Called when a trigger input has data, or on the node's clock tick.
  virtual Status process(ProcessContext& ctx) = 0;

  /// Called once at shutdown, after the last process() and before destruction.
  virtual void close() {}
};

}  // namespace mcdt
