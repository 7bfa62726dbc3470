#pragma once
/// \file
/// NodeRunner: runs one node without the engine, for plugin unit tests (the idea of
/// MediaPipe's CalculatorRunner).
///
/// The runner is the node's ProcessContext. A test opens the node with parameters (the
/// descriptor's defaults are filled in and every value is checked with check_param, as
/// the YAML loader would), sets inputs per port with their stamps, sets the clock, calls
/// process() and reads what the node emitted, per port.
///
/// Input semantics follow the engine's default policies: the trigger port (the first
/// declared input unless set_trigger() names another) is consumed by each run; every
/// other port keeps its packet until it is replaced or cleared ("latest"). A port that
/// has never been set reads as empty, as an unconnected optional input would.
///
/// Ports are named by the node's typed port constants (port.hpp) or by strings.
///
/// \code
///   #include <mcdt/testing/node_runner.hpp>
///
///   using mcdt::demo::Gain;
///   auto r = mcdt::testing::NodeRunner::create<Gain>();
///   ASSERT_TRUE(r.open({{"gain", 2.0}}).ok());          // other params: declared defaults
///   r.set_input(Gain::kIn, mcdt::Scalar{1.5}, mcdt::Stamp{mcdt::from_seconds(1.0), 7, 1});
///   ASSERT_TRUE(r.process().ok());
///   const mcdt::Scalar* out = r.last(Gain::kOut);       // emitted in this run
///   EXPECT_EQ(out->value, 3.0);
///   EXPECT_EQ(r.outputs(Gain::kOut).back().stamp().sequence, 7u);  // outputs keep the stamp
///   EXPECT_FALSE(r.last_did_not_run());
///   r.node<mcdt::demo::Gain>();        // the node object itself, for its own accessors
/// \endcode
///
/// Misuse by the test (unknown port, wrong payload type, process() before open()) throws
/// std::invalid_argument / std::logic_error with a message naming the port and the
/// expected type: a test helper should fail loudly. Misuse by the node (reading or
/// emitting on an undeclared port, a payload of the wrong type) makes process() return
/// InvalidArgument naming the node and the port, as the engine does.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mcdt/descriptor.hpp"
#include "mcdt/node.hpp"
#include "mcdt/packet.hpp"
#include "mcdt/params.hpp"
#include "mcdt/port.hpp"
#include "mcdt/stamp.hpp"
#include "mcdt/status.hpp"

namespace mcdt::testing {

class NodeRunner final : public ProcessContext {
 public:
  /// Runs `node`, described by `descriptor` (normally T::describe()).
  NodeRunner(NodeDescriptor descriptor, std::unique_ptr<Node> node);

  /// A runner for node type T (needs static T::describe() and a default constructor).
  template <class T>
  static NodeRunner create() {
    return NodeRunner(T::describe(), std::make_unique<T>());
  }

  NodeRunner(NodeRunner&&) = default;
  NodeRunner& operator=(NodeRunner&&) = default;
  NodeRunner(const NodeRunner&) = delete;
  NodeRunner& operator=(const NodeRunner&) = delete;
  ~NodeRunner() override;

  /// Opens the node. `params` overrides the declared defaults; an undeclared name, a
  /// value that fails check_param, or a missing required parameter is an
  /// InvalidArgument naming the parameter (the node is not opened). `context.seed`
  /// seeds rng(). Returns the node's own open() status otherwise.
  Status open(const std::map<std::string, ParamValue>& params = {}, NodeContext context = {});

  /// The parameters the node was opened with (defaults filled in).
  const Params& params() const { return params_; }
  const NodeContext& context() const { return context_; }

  // ---- inputs -----------------------------------------------------------------------
  /// Sets the packet on input `port` (declared, of the declared type).
  void set_input_packet(const std::string& port, Packet packet);
  template <class T>
  void set_input(const std::string& port, T value, const Stamp& stamp = {}) {
    set_input_packet(port, make_packet(std::move(value), stamp));
  }
  template <class T>
  void set_input(const Input<T>& port, detail::NonDeducedT<T> value, const Stamp& stamp = {}) {
    set_input_packet(std::string(port.name()), make_packet(std::move(value), stamp));
  }
  void clear_input(const std::string& port);
  template <class T>
  void clear_input(const Input<T>& port) {
    clear_input(std::string(port.name()));
  }
  void clear_inputs();
  /// The port consumed by each run and whose stamp is the run's stamp() (default: the
  /// first declared input).
  void set_trigger(const std::string& port);
  template <class T>
  void set_trigger(const Input<T>& port) {
    set_trigger(std::string(port.name()));
  }

  // ---- clock --------------------------------------------------------------------------
  /// now() for the next runs. Until set, now() is the trigger packet's capture time.
  void set_now(TimeNs t) { now_ = t; }

  // ---- running ------------------------------------------------------------------------
  /// One process() call triggered by the trigger port's packet (or a clock tick when
  /// `tick`). Clears the previous run's per-run state (last(), last_did_not_run()).
  /// Emitting on an undeclared output port or with a payload of the wrong type makes the
  /// call return InvalidArgument (after the node's own status, if that failed first).
  Status process(bool tick = false);
  /// close() on the node (also done by the destructor when opened and not closed).
  void close();

  // ---- results --------------------------------------------------------------------------
  /// Every packet emitted on `port` since open() or the last clear_outputs().
  const std::vector<Packet>& outputs(const std::string& port) const;
  template <class T>
  const std::vector<Packet>& outputs(const Output<T>& port) const {
    return outputs(std::string(port.name()));
  }
  /// Returns and forgets the packets emitted on `port`.
  std::vector<Packet> take_outputs(const std::string& port);
  void clear_outputs();
  /// The newest packet emitted on `port` during the last run, or nullptr.
  template <class T>
  const T* last(const std::string& port) const {
    auto it = last_run_.find(port);
    if (it == last_run_.end() || it->second.empty()) return nullptr;
    return it->second.back().template get<T>();
  }
  template <class T>
  const T* last(const Output<T>& port) const {
    return last<T>(std::string(port.name()));
  }
  /// Number of packets emitted on `port` during the last run.
  std::size_t emitted_last_run(const std::string& port) const;
  template <class T>
  std::size_t emitted_last_run(const Output<T>& port) const {
    return emitted_last_run(std::string(port.name()));
  }
  /// Delays of packets sent with emit_packet_after, per port, in order.
  const std::vector<TimeNs>& emit_delays(const std::string& port) const;

  std::uint64_t runs() const { return runs_; }
  std::uint64_t did_not_run_count() const { return did_not_run_count_; }
  bool last_did_not_run() const { return last_did_not_run_; }
  /// The reason given to did_not_run() in the last run ("" when it ran).
  const std::string& last_did_not_run_reason() const { return last_reason_; }
  /// Every did_not_run reason so far, in order.
  const std::vector<std::string>& did_not_run_reasons() const { return reasons_; }
  /// set_service_time() of the last run, if the node called it.
  std::optional<TimeNs> last_service_time() const { return service_time_; }
  bool ended() const { return ended_; }

  /// The node object. T must be the dynamic type given at construction.
  template <class T>
  T& node() {
    auto* p = dynamic_cast<T*>(node_.get());
    if (!p) throw std::logic_error("NodeRunner::node<T>(): the node is not of that type");
    return *p;
  }
  const NodeDescriptor& descriptor() const { return descriptor_; }

  // ---- ProcessContext (what the node sees) ---------------------------------------------
  TimeNs now() const override;
  const Stamp& stamp() const override { return stamp_; }
  bool is_tick() const override { return tick_; }
  Packet input(std::string_view port) const override { return input_ref(port); }
  void emit_packet(std::string_view port, Packet packet) override;
  void emit_packet_after(std::string_view port, Packet packet, TimeNs delay) override;
  Status did_not_run(const std::string& reason) override;
  void set_service_time(TimeNs t) override { service_time_ = t; }
  void end_of_stream() override { ended_ = true; }
  std::mt19937_64& rng() override { return rng_; }

 protected:
  const Packet& input_ref(std::string_view port) const override;

 private:
  const PortSpec& input_spec(const std::string& port) const;

  NodeDescriptor descriptor_;
  std::unique_ptr<Node> node_;
  Params params_;
  NodeContext context_;
  bool opened_ = false, closed_ = false;
  std::string trigger_;
  std::map<std::string, Packet, std::less<>> inputs_;
  std::map<std::string, std::vector<Packet>, std::less<>> outputs_;
  std::map<std::string, std::vector<Packet>, std::less<>> last_run_;
  std::map<std::string, std::vector<TimeNs>, std::less<>> delays_;
  mutable std::vector<std::string> misuse_;  ///< the node's misuse in this run
  std::optional<TimeNs> now_;
  Stamp stamp_{};
  bool tick_ = false;
  std::uint64_t runs_ = 0, did_not_run_count_ = 0, ticks_ = 0;
  bool last_did_not_run_ = false;
  std::string last_reason_;
  std::vector<std::string> reasons_;
  std::optional<TimeNs> service_time_;
  bool ended_ = false;
  std::mt19937_64 rng_;
};

}  // namespace mcdt::testing
