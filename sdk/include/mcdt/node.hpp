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
///     static constexpr mcdt::Input<mcdt::Scalar> kIn{"in"};     // see port.hpp
///     static constexpr mcdt::Output<mcdt::Scalar> kOut{"out"};
///     static mcdt::NodeDescriptor describe();          // ports and parameters
///     mcdt::Status open(const mcdt::Params& p, const mcdt::NodeContext&) override {
///       gain_ = p.get<double>("gain");
///       return mcdt::OkStatus();
///     }
///     mcdt::Status process(mcdt::ProcessContext& ctx) override {
///       const mcdt::Scalar* in = ctx.get(kIn);
///       if (!in) return ctx.did_not_run("no input");
///       ctx.emit(kOut, mcdt::Scalar{in->value * gain_});
///       return mcdt::OkStatus();
///     }
///    private:
///     double gain_ = 1.0;
///   };
/// \endcode

#include <cstdint>
#include <random>
#include <string>
#include <string_view>

#include "mcdt/packet.hpp"
#include "mcdt/params.hpp"
#include "mcdt/port.hpp"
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
  /// (never arrived, consumed, or older than the port's staleness bound). Reading a port
  /// the descriptor does not declare fails the run with an error naming node and port.
  virtual Packet input(std::string_view port) const = 0;
  template <class T>
  Packet input(const Input<T>& port) const {
    return input_ref(port.name());
  }

  /// Typed input; nullptr when absent. The slot lives for the whole process() call.
  template <class T>
  const T* get(const Input<T>& port) const {
    return input_ref(port.name()).template get<T>();
  }
  /// String form, for plugins without port constants: nullptr when absent or of another type.
  template <class T>
  const T* get(std::string_view port) const {
    return input_ref(port).template get<T>();
  }

  /// Publishes a packet on output `port`. An undeclared port or a packet of another type
  /// than the port's is reported as an error at the end of the run.
  virtual void emit_packet(std::string_view port, Packet packet) = 0;
  template <class T>
  void emit_packet(const Output<T>& port, Packet packet) {
    emit_packet(port.name(), std::move(packet));
  }

  /// Publishes a value with this run's stamp (or an explicit one). With a typed port the
  /// value's type is checked at compile time.
  template <class T>
  void emit(const Output<T>& port, detail::NonDeducedT<T> value) {
    emit_packet(port.name(), make_packet(std::move(value), stamp()));
  }
  template <class T>
  void emit(const Output<T>& port, detail::NonDeducedT<T> value, const Stamp& s) {
    emit_packet(port.name(), make_packet(std::move(value), s));
  }
  template <class T>
  void emit(std::string_view port, T value) {
    emit_packet(port, make_packet(std::move(value), stamp()));
  }
  template <class T>
  void emit(std::string_view port, T value, const Stamp& s) {
    emit_packet(port, make_packet(std::move(value), s));
  }

  /// Publishes a packet that reaches consumers `delay` after the end of this run (a
  /// transport's latency). Deterministic mode schedules it on the simulated clock.
  virtual void emit_packet_after(std::string_view port, Packet packet, TimeNs delay) = 0;
  template <class T>
  void emit_packet_after(const Output<T>& port, Packet packet, TimeNs delay) {
    emit_packet_after(port.name(), std::move(packet), delay);
  }

  /// Marks this call as "did not run on this frame" (distinct from "ran and found
  /// nothing"). Counted per node with its reason (RunSummary keeps the most frequent
  /// ones); returns OkStatus() so a node can `return ctx.did_not_run(...)`.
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
  virtual const Packet& input_ref(std::string_view port) const = 0;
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
