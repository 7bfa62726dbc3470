#pragma once
// In-process node types for the engine tests, registered with PluginRegistry::add_static,
// plus small helpers to build PipelineSpecs in code.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <mcdt/engine.hpp>
#include <mcdt/messages/scalar.hpp>
#include <mcdt/plugin.hpp>

namespace engine_test {

using namespace mcdt;

/// What a logging node saw in one run.
struct Seen {
  TimeNs now = 0;
  Stamp stamp;
  bool tick = false;
  bool has_in = false;
  double in = 0;
  bool has_aux = false;
  double aux = 0;
  Stamp aux_stamp;
};

/// Global, thread-safe log keyed by node name (tests clear it in SetUp).
class Log {
 public:
  static Log& get() {
    static Log l;
    return l;
  }
  void add(const std::string& node, const Seen& s) {
    std::lock_guard<std::mutex> lk(m_);
    map_[node].push_back(s);
  }
  std::vector<Seen> of(const std::string& node) {
    std::lock_guard<std::mutex> lk(m_);
    return map_[node];
  }
  void clear() {
    std::lock_guard<std::mutex> lk(m_);
    map_.clear();
  }

 private:
  std::mutex m_;
  std::map<std::string, std::vector<Seen>> map_;
};

/// counter: a ticking source emitting Scalar{tick index}; `limit` > 0 ends the stream
/// after that many packets.
class Counter : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("counter", NodeKind::kSource, "Emits 0, 1, 2, ... on its clock.")
        .output<Scalar>("out", "the tick index")
        .param(ParamSpec::Int("limit").def(0).at_least(0.0).doc("packets to emit (0: no end)"));
  }
  Status open(const Params& p, const NodeContext&) override {
    limit_ = p.get_or<std::int64_t>("limit", 0);
    return OkStatus();
  }
  Status process(ProcessContext& ctx) override {
    if (!ctx.is_tick()) return InvalidArgument("counter runs only on ticks");
    ctx.emit("out", Scalar{static_cast<double>(ctx.stamp().sequence)});
    if (limit_ > 0 && ++count_ >= limit_) ctx.end_of_stream();
    return OkStatus();
  }

 private:
  std::int64_t limit_ = 0, count_ = 0;
};

/// noise_source: emits a raw 64-bit draw of its rng (as the double's bits are not
/// portable through arithmetic, the value is draw >> 11, exact in a double).
class NoiseSource : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("noise_source", NodeKind::kSource, "Emits rng draws.")
        .output<Scalar>("out", "draw >> 11");
  }
  Status process(ProcessContext& ctx) override {
    ctx.emit("out", Scalar{static_cast<double>(ctx.rng()() >> 11)});
    return OkStatus();
  }
};

/// gain: out = in * gain (+ the latest aux when connected); passes the input stamp on.
class Gain : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("gain", NodeKind::kFilter, "Multiplies a scalar.")
        .input<Scalar>("in", "value")
        .optional_input<Scalar>("aux", "added when present")
        .output<Scalar>("out", "scaled value")
        .param(ParamSpec::Double("gain").def(1.0).range(-1e9, 1e9).doc("multiplier"))
        .param(ParamSpec::Bool("jitter").def(false).doc("add an rng draw (draw >> 11)"))
        .param(ParamSpec::Double("service_ms").def(0.0).range(0.0, 1e6).doc("set_service_time per run"));
  }
  Status open(const Params& p, const NodeContext&) override {
    gain_ = p.get_or<double>("gain", 1.0);
    jitter_ = p.get_or<bool>("jitter", false);
    service_ms_ = p.get_or<double>("service_ms", 0.0);
    return OkStatus();
  }
  Status process(ProcessContext& ctx) override {
    const auto* in = ctx.get<Scalar>("in");
    if (!in) return ctx.did_not_run("no input");
    double v = in->value * gain_;
    if (const auto* aux = ctx.get<Scalar>("aux")) v += aux->value;
    if (jitter_) v += static_cast<double>(ctx.rng()() >> 11);
    if (service_ms_ > 0) ctx.set_service_time(from_millis(service_ms_));
    ctx.emit("out", Scalar{v});
    return OkStatus();
  }

 private:
  double gain_ = 1.0, service_ms_ = 0.0;
  bool jitter_ = false;
};

/// logger: records every run (its "in" trigger and "aux" latest/feedback input) in Log,
/// and forwards "in" to "out".
class Logger : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("logger", NodeKind::kSink, "Records what it sees.")
        .optional_input<Scalar>("in", "main input")
        .optional_input<Scalar>("aux", "side input")
        .output<Scalar>("out", "in, forwarded");
  }
  Status open(const Params&, const NodeContext& c) override {
    name_ = c.node_name;
    return OkStatus();
  }
  Status process(ProcessContext& ctx) override {
    Seen s;
    s.now = ctx.now();
    s.stamp = ctx.stamp();
    s.tick = ctx.is_tick();
    Packet in = ctx.input("in");
    if (const auto* v = in.get<Scalar>()) {
      s.has_in = true;
      s.in = v->value;
    }
    Packet aux = ctx.input("aux");
    if (const auto* v = aux.get<Scalar>()) {
      s.has_aux = true;
      s.aux = v->value;
      s.aux_stamp = aux.stamp();
    }
    Log::get().add(name_, s);
    if (in) ctx.emit_packet("out", in);
    return OkStatus();
  }

 private:
  std::string name_;
};

/// pair: sum of two synchronised inputs a and b, stamped like a.
class Pair : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("pair", NodeKind::kFilter, "a + b.")
        .input<Scalar>("a", "first")
        .input<Scalar>("b", "second")
        .output<Scalar>("out", "a + b");
  }
  Status process(ProcessContext& ctx) override {
    const auto* a = ctx.get<Scalar>("a");
    const auto* b = ctx.get<Scalar>("b");
    if (!a || !b) return InvalidArgument("pair ran without both inputs");
    ctx.emit("out", Scalar{a->value + b->value});
    return OkStatus();
  }
};

/// failer: passes "in" to "out", fails on the Nth packet (1-based): returns an error,
/// or throws when `throw` is set.
class Failer : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("failer", NodeKind::kFilter, "Fails on the Nth packet.")
        .input<Scalar>("in", "value")
        .output<Scalar>("out", "value")
        .param(ParamSpec::Int("fail_at").def(3).at_least(1.0).doc("packet that fails"))
        .param(ParamSpec::Bool("throw").def(false).doc("throw instead of returning"))
        .param(ParamSpec::Bool("every").def(false).doc("fail on every packet from fail_at on"));
  }
  Status open(const Params& p, const NodeContext&) override {
    fail_at_ = p.get_or<std::int64_t>("fail_at", 3);
    throw_ = p.get_or<bool>("throw", false);
    every_ = p.get_or<bool>("every", false);
    return OkStatus();
  }
  Status process(ProcessContext& ctx) override {
    ++n_;
    if (n_ == fail_at_ || (every_ && n_ > fail_at_)) {
      if (throw_) throw std::runtime_error("kaboom");
      return Internal("boom");
    }
    ctx.emit_packet("out", ctx.input("in"));
    return OkStatus();
  }

 private:
  std::int64_t fail_at_ = 3, n_ = 0;
  bool throw_ = false, every_ = false;
};

/// skipper: "did not run" on odd values, forwards even ones.
class Skipper : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("skipper", NodeKind::kDetector, "Skips odd values.")
        .input<Scalar>("in", "value")
        .output<Scalar>("out", "even values");
  }
  Status process(ProcessContext& ctx) override {
    const auto* in = ctx.get<Scalar>("in");
    if (static_cast<std::int64_t>(in->value) % 2 != 0) return ctx.did_not_run("odd");
    ctx.emit("out", *in);
    return OkStatus();
  }
};

/// delayer: re-emits "in" `delay_ms` after the end of the run (a transport's latency).
class Delayer : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("delayer", NodeKind::kTransport, "Delays packets.")
        .input<Scalar>("in", "value")
        .output<Scalar>("out", "value, later")
        .param(ParamSpec::Double("delay_ms").def(50.0).range(0.0, 1e6).doc("latency (ms)"));
  }
  Status open(const Params& p, const NodeContext&) override {
    delay_ = from_millis(p.get_or<double>("delay_ms", 50.0));
    return OkStatus();
  }
  Status process(ProcessContext& ctx) override {
    ctx.emit_packet_after("out", ctx.input("in"), delay_);
    return OkStatus();
  }

 private:
  TimeNs delay_ = 0;
};

/// bad_open: open() fails.
class BadOpen : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("bad_open", NodeKind::kFilter, "Cannot open.").optional_input<Scalar>("in", "value");
  }
  Status open(const Params&, const NodeContext&) override { return Unavailable("camera /dev/video9 not found"); }
  Status process(ProcessContext&) override { return OkStatus(); }
};

/// bad_emit: emits on a port it does not have.
class BadEmit : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("bad_emit", NodeKind::kFilter, "Emits on a wrong port.")
        .input<Scalar>("in", "value")
        .output<Scalar>("out", "value");
  }
  Status process(ProcessContext& ctx) override {
    ctx.emit("outt", Scalar{1});
    return OkStatus();
  }
};

/// picky (typed ports): "did not run" with "odd" on odd values, "multiple of four" on
/// multiples of 4, and "value <n>" for every value when `name_value` is set.
class Picky : public Node {
 public:
  static constexpr Input<Scalar> kIn{"in"};
  static constexpr Output<Scalar> kOut{"out"};
  static NodeDescriptor describe() {
    return NodeDescriptor("picky", NodeKind::kFilter, "Skips values, saying why.")
        .input(kIn, "value")
        .output(kOut, "the values it kept")
        .param({"name_value", ParamType::kBool, false, {}, {}, {}, {}, "every value its own reason"});
  }
  Status open(const Params& p, const NodeContext&) override {
    name_value_ = p.get_or<bool>("name_value", false);
    return OkStatus();
  }
  Status process(ProcessContext& ctx) override {
    const Scalar* in = ctx.get(kIn);
    const auto v = static_cast<std::int64_t>(in->value);
    if (name_value_) return ctx.did_not_run("value " + std::to_string(v));
    if (v % 2 != 0) return ctx.did_not_run("odd");
    if (v % 4 == 0) return ctx.did_not_run("multiple of four");
    ctx.emit(kOut, *in);
    return OkStatus();
  }

 private:
  bool name_value_ = false;
};

/// bad_read: reads an input port it does not declare (a typo of "in").
class BadRead : public Node {
 public:
  static NodeDescriptor describe() {
    return NodeDescriptor("bad_read", NodeKind::kFilter, "Reads a wrong port.")
        .input<Scalar>("in", "value")
        .output<Scalar>("out", "value");
  }
  Status process(ProcessContext& ctx) override {
    if (!ctx.get<Scalar>("inn")) return ctx.did_not_run("no input");
    return OkStatus();
  }
};

inline std::shared_ptr<PluginRegistry> make_registry() {
  auto reg = std::make_shared<PluginRegistry>();
  PluginManifest m{"engine_test", "engine test nodes", {}};
  PluginBuilder b(m);
  b.add<Counter>()
      .add<NoiseSource>()
      .add<Gain>()
      .add<Logger>()
      .add<Pair>()
      .add<Failer>()
      .add<Skipper>()
      .add<Delayer>()
      .add<BadOpen>()
      .add<BadEmit>()
      .add<Picky>()
      .add<BadRead>();
  reg->add_static(std::move(m));
  return reg;
}

// ---- spec helpers ---------------------------------------------------------------------

inline InputBinding from(const std::string& port, const std::string& node_dot_port,
                         InputPolicy policy = InputPolicy::kTrigger) {
  InputBinding b;
  b.port = port;
  auto dot = node_dot_port.rfind('.');
  b.from_node = node_dot_port.substr(0, dot);
  b.from_port = node_dot_port.substr(dot + 1);
  b.policy = policy;
  return b;
}
inline InputBinding queue(const std::string& port, const std::string& src, std::size_t n, OverflowAction a) {
  InputBinding b = from(port, src, InputPolicy::kQueue);
  b.queue_size = n;
  b.overflow = a;
  return b;
}
inline InputBinding sync(const std::string& port, const std::string& src, TimeNs tol) {
  InputBinding b = from(port, src, InputPolicy::kSync);
  b.sync_tolerance = tol;
  return b;
}
inline InputBinding feedback(const std::string& port, const std::string& src, std::optional<TimeNs> staleness) {
  InputBinding b = from(port, src, InputPolicy::kLatest);
  b.feedback = true;
  b.max_staleness = staleness;
  return b;
}
inline InputBinding external(const std::string& port, InputPolicy policy = InputPolicy::kTrigger) {
  InputBinding b;
  b.port = port;
  b.external = true;
  b.policy = policy;
  return b;
}

inline NodeSpec node(const std::string& name, const std::string& type, std::vector<InputBinding> inputs = {},
                     std::map<std::string, ParamValue> params = {}) {
  NodeSpec n;
  n.name = name;
  n.type = type;
  n.inputs = std::move(inputs);
  n.params = Params(std::move(params));
  return n;
}
inline NodeSpec source(const std::string& name, double hz, std::map<std::string, ParamValue> params = {},
                       const std::string& type = "counter") {
  NodeSpec n = node(name, type, {}, std::move(params));
  n.tick_hz = hz;
  return n;
}

inline PipelineSpec pipeline(std::vector<NodeSpec> nodes, std::optional<TimeNs> duration,
                             SchedulerMode mode = SchedulerMode::kDeterministic) {
  PipelineSpec s;
  s.name = "test";
  s.mode = mode;
  s.duration = duration;
  s.nodes = std::move(nodes);
  return s;
}

inline std::unique_ptr<Engine> make_engine(PipelineSpec spec, std::shared_ptr<PluginRegistry> reg = nullptr) {
  if (!reg) reg = make_registry();
  auto e = Engine::from_spec(std::move(spec), reg);
  if (!e) throw std::runtime_error(e.status().to_string());
  return std::move(*e);
}

inline const PortStats& port(const RunSummary& s, const std::string& node, const std::string& port) {
  static PortStats none;
  const NodeStats* n = s.node(node);
  if (!n) return none;
  for (const auto& p : n->inputs)
    if (p.port == port) return p;
  return none;
}

}  // namespace engine_test
