// mcdt::Engine: building the runtime graph from a PipelineSpec, the public API, the
// lifecycle (open, run, shutdown order) and the summaries.

#include "mcdt/engine.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <string_view>
#include <thread>

#include "engine/engine_impl.hpp"
#include "mcdt/config.hpp"

namespace mcdt {

std::string NodeError::str() const {
  char t[48];
  std::snprintf(t, sizeof t, "%.3f", seconds(stamp.capture_time));
  std::string s = "node '" + node + "' (" + type + ") at t=" + t + " s seq " + std::to_string(stamp.sequence);
  if (stamp.robot_id != 0) s += " robot " + std::to_string(stamp.robot_id);
  return s + ": " + status.message();
}

const NodeStats* RunSummary::node(const std::string& name) const {
  for (const auto& n : nodes)
    if (n.name == name) return &n;
  return nullptr;
}

namespace engine_detail {

Runtime::~Runtime() {
  stop_requested.store(true);
  if (rt_threads_running) rt_shutdown();
  close_nodes();
  // Release every packet before any node (their payloads may come from plugin code),
  // then the nodes, then the registry: libraries unload last.
  heap.clear();
  inbox.clear();
  timer_heap.clear();
  prestart_pushes.clear();
  for (auto& n : nodes) {
    if (n->ctx) {
      n->ctx->release_inputs();
      n->ctx->out.clear();
    }
    for (auto& p : n->inputs) {
      p.ring.clear();
      p.blocked.clear();
      p.subscribers.clear();
    }
    for (auto& o : n->outputs) o.subscribers.clear();
  }
  for (auto& n : nodes) n->ctx.reset();
  nodes.clear();
  executors.clear();
  registry.reset();
}

Result<std::unique_ptr<Runtime>> Runtime::build(PipelineSpec spec_in, std::shared_ptr<PluginRegistry> reg,
                                                bool default_threads_set) {
  auto rt = std::make_unique<Runtime>();
  rt->registry = std::move(reg);
  rt->spec = std::move(spec_in);
  PipelineSpec& s = rt->spec;

  // Executors: "default" first.
  std::vector<std::string> exec_names{"default"};
  rt->executors.push_back(std::make_unique<Executor>());
  rt->executors[0]->name = "default";
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  rt->executors[0]->threads = static_cast<int>(hw);
  for (const auto& e : s.executors) {
    if (e.name == "default") {
      if (default_threads_set && e.threads >= 1) rt->executors[0]->threads = e.threads;
      continue;
    }
    if (std::find(exec_names.begin(), exec_names.end(), e.name) != exec_names.end()) continue;
    exec_names.push_back(e.name);
    auto ex = std::make_unique<Executor>();
    ex->name = e.name;
    ex->threads = std::max(1, e.threads);
    rt->executors.push_back(std::move(ex));
  }

  std::map<std::string, std::uint32_t> by_name;
  std::vector<std::string> node_names;
  for (std::uint32_t i = 0; i < s.nodes.size(); ++i) {
    const NodeSpec& ns = s.nodes[i];
    if (!by_name.emplace(ns.name, i).second)
      return InvalidArgument("duplicate node name '" + ns.name + "'; node names must be unique");
    node_names.push_back(ns.name);
  }

  for (std::uint32_t i = 0; i < s.nodes.size(); ++i) {
    const NodeSpec& ns = s.nodes[i];
    const NodeDescriptor* desc = rt->registry->find(ns.type);
    if (!desc)
      return NotFound("node '" + ns.name + "': unknown node type '" + ns.type + "'" +
                      did_you_mean_hint(ns.type, rt->registry->node_types()) +
                      ". Known node types: " + join_list(rt->registry->node_types()));
    auto inst = rt->registry->create(ns.type);
    if (!inst) return inst.status().with_context("node '" + ns.name + "' (" + ns.type + ")");

    auto n = std::make_unique<NodeRt>();
    n->index = i;
    n->name = ns.name;
    n->type = ns.type;
    n->robot_id = ns.robot_id;
    n->spec = &ns;
    n->instance = std::move(*inst);
    n->nctx.node_name = ns.name;
    n->nctx.type_name = ns.type;
    n->nctx.robot_id = ns.robot_id;
    n->nctx.seed = node_seed(s.seed, ns.name);
    n->nctx.deterministic = s.mode == SchedulerMode::kDeterministic;
    n->rng.seed(n->nctx.seed);
    n->on_error = ns.on_error.value_or(s.on_error);
    n->service_time = std::max<TimeNs>(0, ns.service_time);
    n->tick_hz = ns.tick_hz;
    n->tick_offset = std::max<TimeNs>(0, ns.tick_offset);
    n->ticking = ns.tick_hz > 0.0;
    auto eit = std::find(exec_names.begin(), exec_names.end(), ns.executor);
    if (eit == exec_names.end())
      return NotFound("node '" + ns.name + "': unknown executor '" + ns.executor + "'" +
                      did_you_mean_hint(ns.executor, exec_names) + ". Declared executors: " + join_list(exec_names));
    n->executor = static_cast<std::uint32_t>(eit - exec_names.begin());
    for (const auto& ps : desc->inputs()) {
      InPort p;
      p.name = ps.name;
      p.type = TypeId::parse(ps.type_id);
      p.ring.reset(1);
      n->inputs.push_back(std::move(p));
    }
    for (const auto& ps : desc->outputs()) {
      OutPort o;
      o.name = ps.name;
      o.type = TypeId::parse(ps.type_id);
      n->outputs.push_back(std::move(o));
    }
    rt->nodes.push_back(std::move(n));
  }

  // Bindings: the first binding of a port sets its policy; every non-external binding
  // becomes an edge on its producer's output port.
  std::vector<std::vector<std::uint32_t>> succ(s.nodes.size());
  for (std::uint32_t i = 0; i < s.nodes.size(); ++i) {
    const NodeSpec& ns = s.nodes[i];
    NodeRt& n = *rt->nodes[i];
    std::vector<bool> configured(n.inputs.size(), false);
    for (const auto& b : ns.inputs) {
      std::uint32_t pi = 0;
      while (pi < n.inputs.size() && n.inputs[pi].name != b.port) ++pi;
      if (pi == n.inputs.size()) {
        std::vector<std::string> names;
        for (const auto& p : n.inputs) names.push_back(p.name);
        return NotFound("node '" + ns.name + "' (" + ns.type + "): unknown input port '" + b.port + "'" +
                        did_you_mean_hint(b.port, names) + ". Inputs: " + join_list(names));
      }
      InPort& p = n.inputs[pi];
      if (!configured[pi]) {
        configured[pi] = true;
        // A feedback edge is a non-triggering latest slot with a staleness bound, unless
        // it is a queue: then every packet counts and triggers (commands of N robots).
        if (b.feedback && b.policy != InputPolicy::kQueue) {
          p.kind = PortKind::kFeedback;
          p.max_staleness = b.max_staleness;
          p.ring.reset(1);
        } else {
          switch (b.policy) {
            case InputPolicy::kTrigger:
              p.kind = PortKind::kTrigger;
              p.ring.reset(1);
              break;
            case InputPolicy::kLatest:
              p.kind = PortKind::kLatest;
              p.ring.reset(1);
              break;
            case InputPolicy::kQueue:
              p.kind = PortKind::kQueue;
              p.overflow = b.overflow;
              p.ring.reset(std::max<std::size_t>(1, b.queue_size));
              break;
            case InputPolicy::kSync:
              p.kind = PortKind::kSync;
              p.ring.reset(std::max<std::size_t>(1, b.queue_size));
              n.sync_ports.push_back(pi);
              n.sync_tolerance = std::max(n.sync_tolerance, b.sync_tolerance);
              break;
          }
        }
        p.triggers = p.kind == PortKind::kTrigger || p.kind == PortKind::kQueue || p.kind == PortKind::kSync;
      }
      if (b.external) {
        p.external = true;
        continue;
      }
      auto pit = by_name.find(b.from_node);
      if (pit == by_name.end())
        return NotFound("node '" + ns.name + "': input '" + b.port + "' reads from unknown node '" + b.from_node +
                        "'" + did_you_mean_hint(b.from_node, node_names));
      NodeRt& prod = *rt->nodes[pit->second];
      std::uint32_t oi = 0;
      while (oi < prod.outputs.size() && prod.outputs[oi].name != b.from_port) ++oi;
      if (oi == prod.outputs.size()) {
        std::vector<std::string> names;
        for (const auto& o : prod.outputs) names.push_back(o.name);
        return NotFound("node '" + ns.name + "': input '" + b.port + "' reads from '" + b.from_node + "." +
                        b.from_port + "', which has no such output" + did_you_mean_hint(b.from_port, names) +
                        ". Outputs of '" + prod.type + "': " + join_list(names));
      }
      prod.outputs[oi].edges.push_back(Edge{i, pi, b.accept, b.feedback && b.policy != InputPolicy::kQueue});
      if (!b.feedback) succ[pit->second].push_back(i);
    }
  }

  // Graph order (Kahn, ties by spec order); anything left in a cycle goes last.
  {
    const std::size_t N = s.nodes.size();
    std::vector<int> indeg(N, 0);
    for (const auto& v : succ)
      for (auto w : v) ++indeg[w];
    std::vector<bool> done(N, false);
    for (std::size_t round = 0; round < N; ++round) {
      std::size_t pick = N;
      for (std::size_t v = 0; v < N; ++v)
        if (!done[v] && indeg[v] == 0) {
          pick = v;
          break;
        }
      if (pick == N) break;
      done[pick] = true;
      rt->topo.push_back(static_cast<std::uint32_t>(pick));
      for (auto w : succ[pick]) --indeg[w];
    }
    for (std::size_t v = 0; v < N; ++v)
      if (!done[v]) rt->topo.push_back(static_cast<std::uint32_t>(v));
  }

  for (auto& n : rt->nodes) n->ctx = std::make_unique<Context>(rt.get(), n.get());
  return rt;
}

Status Runtime::start() {
  if (started) return start_status;
  started = true;
  wall_start = last_progress = std::chrono::steady_clock::now();
  for (auto idx : topo) {
    NodeRt& n = *nodes[idx];
    Status st = n.instance->open(n.spec->params, n.nctx);
    if (!st.ok()) {
      start_status = Status(st.code(), "node '" + n.name + "' (" + n.type + "): open() failed: " + st.message());
      std::lock_guard<std::mutex> lk(status_m);
      stop_status = start_status;
      halted.store(true);
      return start_status;
    }
    n.opened = true;
  }
  if (realtime())
    rt_start();
  else
    det_start();
  return OkStatus();
}

namespace {
struct Lookup {
  NodeRt* node = nullptr;
  int input = -1;
  int output = -1;
};
}  // namespace

/// Resolves "node.port" without allocating on success (push() is on the app's hot path);
/// the error texts with their suggestions are built only on failure.
static Status find_port(const Runtime& rt, const std::string& node_port, Lookup& out) {
  auto dot = node_port.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == node_port.size())
    return InvalidArgument("expected \"node.port\", got '" + node_port + "'");
  const std::string_view node(node_port.data(), dot);
  const std::string_view port(node_port.data() + dot + 1, node_port.size() - dot - 1);
  for (const auto& n : rt.nodes)
    if (n->name == node) {
      out.node = n.get();
      break;
    }
  if (!out.node) {
    std::vector<std::string> names;
    for (const auto& n : rt.nodes) names.push_back(n->name);
    return NotFound("unknown node '" + std::string(node) + "' in '" + node_port + "'" +
                    did_you_mean_hint(std::string(node), names));
  }
  for (std::size_t i = 0; i < out.node->outputs.size(); ++i)
    if (out.node->outputs[i].name == port) out.output = static_cast<int>(i);
  for (std::size_t i = 0; i < out.node->inputs.size(); ++i)
    if (out.node->inputs[i].name == port) out.input = static_cast<int>(i);
  if (out.input < 0 && out.output < 0) {
    std::vector<std::string> outs, ins, ports;
    for (const auto& o : out.node->outputs) outs.push_back(o.name);
    for (const auto& i : out.node->inputs) ins.push_back(i.name);
    ports = outs;
    ports.insert(ports.end(), ins.begin(), ins.end());
    return NotFound("node '" + std::string(node) + "' (" + out.node->type + ") has no port '" + std::string(port) +
                    "'" + did_you_mean_hint(std::string(port), ports) + ". Outputs: " + (outs.empty() ? "none" : join_list(outs)) +
                    "; inputs: " + (ins.empty() ? "none" : join_list(ins)));
  }
  return OkStatus();
}

static std::string external_inputs(const Runtime& rt) {
  std::vector<std::string> v;
  for (const auto& n : rt.nodes)
    for (const auto& p : n->inputs)
      if (p.external) v.push_back(n->name + "." + p.name);
  return v.empty() ? std::string("none (mark an input binding `external: true`)") : join_list(v);
}

Status Runtime::push(const std::string& node_port, Packet packet) {
  Lookup l;
  Status st = find_port(*this, node_port, l);
  if (!st.ok()) return Status(st.code(), st.message() + ". External inputs: " + external_inputs(*this));
  if (l.input < 0 || !l.node->inputs[l.input].external)
    return FailedPrecondition("'" + node_port + "' is not an external input; push() feeds only inputs bound with "
                              "`external: true`. External inputs: " + external_inputs(*this));
  InPort& p = l.node->inputs[l.input];
  if (packet.empty()) return InvalidArgument("push('" + node_port + "'): empty packet");
  if (!p.type.matches(packet.type()))
    return InvalidArgument("push('" + node_port + "'): packet is " + packet.type().id() + ", the port expects " +
                           p.type.id);
  if (finished) return FailedPrecondition("push('" + node_port + "'): the run has finished");
  if (!realtime()) {
    Event e;
    e.kind = Event::kDeliverIn;
    e.node = l.node->index;
    e.port = static_cast<std::uint32_t>(l.input);
    e.packet = std::move(packet);
    std::lock_guard<std::mutex> lk(inbox_m);
    inbox.push_back(std::move(e));
    inbox_flag.store(true, std::memory_order_release);
    return OkStatus();
  }
  {
    std::lock_guard<std::mutex> lk(inbox_m);
    if (stopping.load()) return FailedPrecondition("push('" + node_port + "'): the engine is stopping");
    if (!rt_threads_running) {
      prestart_pushes.push_back({l.node->index, {static_cast<std::uint32_t>(l.input), std::move(packet)}});
      return OkStatus();
    }
  }
  rt_deliver(*l.node, static_cast<std::uint32_t>(l.input), std::move(packet), true);
  return OkStatus();
}

Status Runtime::subscribe(const std::string& node_port, Engine::Subscriber cb) {
  if (!cb) return InvalidArgument("subscribe('" + node_port + "'): empty callback");
  if (realtime() && started)
    return FailedPrecondition("subscribe('" + node_port + "'): subscribe before start() in realtime mode");
  Lookup l;
  MCDT_RETURN_IF_ERROR(find_port(*this, node_port, l));
  if (l.output >= 0)
    l.node->outputs[l.output].subscribers.push_back(std::move(cb));
  else
    l.node->inputs[l.input].subscribers.push_back(std::move(cb));
  return OkStatus();
}

Status Runtime::step() {
  if (realtime()) return FailedPrecondition("step() is for deterministic mode; use run() or run_until()");
  if (finished) return FailedPrecondition("step(): the run has finished");
  MCDT_RETURN_IF_ERROR(start());
  det_drain_inbox();
  if (halted.load()) return stop_status;
  if (heap.empty()) return OutOfRange("step(): nothing left to do at t=" + std::to_string(seconds(det_now)) + " s");
  (void)det_run_events(heap.front().t, true);
  std::lock_guard<std::mutex> lk(status_m);
  return stop_status;
}

Status Runtime::run_until(TimeNs t) {
  if (finished) return FailedPrecondition("run_until(): the run has finished");
  MCDT_RETURN_IF_ERROR(start());
  if (!realtime()) {
    if (det_run_events(t, true)) det_now = std::max(det_now, t);
  } else {
    const TimeNs deadline = rt_t0 + t;
    while (!stop_requested.load() && steady_now() < deadline) {
      std::unique_lock<std::mutex> lk(run_m);
      run_cv.wait_until(lk, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(
                                std::min(deadline, steady_now() + 100'000'000))));
    }
  }
  std::lock_guard<std::mutex> lk(status_m);
  return stop_status;
}

RunSummary Runtime::run() {
  if (finished) return summary();
  if (start().ok()) {
    if (!realtime()) {
      const bool normal = spec.duration ? det_run_events(*spec.duration, false)
                                        : det_run_events(std::numeric_limits<TimeNs>::max(), true);
      if (normal && spec.duration) det_now = std::max(det_now, *spec.duration);
      end_time = det_now;
    } else {
      std::optional<TimeNs> deadline;
      if (spec.duration) deadline = rt_t0 + *spec.duration;
      (void)rt_wait_until(deadline);
    }
  }
  finish();
  return summary();
}

void Runtime::finish() {
  if (finished) return;
  if (realtime()) {
    rt_shutdown();
    end_time = steady_now();
  }
  close_nodes();
  wall_seconds = started ? std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() : 0;
  finished = true;
}

void Runtime::close_nodes() {
  for (auto idx : topo) {
    NodeRt& n = *nodes[idx];
    if (!n.opened) continue;
    n.opened = false;
    n.instance->close();
  }
}

void Runtime::stop() {
  stop_requested.store(true);
  std::lock_guard<std::mutex> lk(run_m);
  run_cv.notify_all();
}

void Runtime::set_progress(std::function<void(const Progress&)> cb, double every) {
  progress_cb = std::move(cb);
  progress_every = every > 0 ? every : 0.5;
}

TimeNs Runtime::now() const {
  if (!realtime()) return det_now;
  return finished ? end_time : steady_now();
}

RunSummary Runtime::summary() const {
  RunSummary s;
  s.end_time = finished ? end_time : now();
  s.wall_seconds = finished ? wall_seconds
                            : (started ? std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start)
                                             .count()
                                       : 0.0);
  s.nodes.reserve(nodes.size());
  for (const auto& np : nodes) {
    NodeRt& n = *np;
    std::lock_guard<std::mutex> lk(n.m);
    NodeStats ns;
    ns.name = n.name;
    ns.type = n.type;
    ns.runs = n.runs;
    ns.did_not_run = n.dnr;
    ns.errors = n.errors;
    ns.emitted = n.emitted;
    for (const auto& p : n.inputs) ns.inputs.push_back(PortStats{p.name, p.received, p.dropped, p.stale});
    s.nodes.push_back(std::move(ns));
  }
  std::lock_guard<std::mutex> lk(status_m);
  s.status = stop_status;
  s.errors = errors;
  return s;
}

}  // namespace engine_detail

// ---------------------------------------------------------------------------------------
// Engine

struct Engine::Impl {
  std::unique_ptr<engine_detail::Runtime> rt;
};

Engine::Engine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Engine::~Engine() = default;

Result<std::unique_ptr<Engine>> Engine::from_spec(PipelineSpec spec, std::shared_ptr<PluginRegistry> registry,
                                                  EngineOptions options) {
  if (!registry) return InvalidArgument("Engine::from_spec: the plugin registry is null");
  Diagnostics diags;
  auto pipeline = validate_pipeline(std::move(spec), *registry, diags);
  if (!pipeline) {
    std::string text = diags.str();
    return Status(pipeline.status().code(), pipeline.status().message() + (text.empty() ? "" : "\n" + text));
  }
  return from_spec(std::move(*pipeline), std::move(registry), std::move(options));
}

Result<std::unique_ptr<Engine>> Engine::from_spec(ValidatedPipeline pipeline, std::shared_ptr<PluginRegistry> registry,
                                                  EngineOptions options) {
  if (!registry) return InvalidArgument("Engine::from_spec: the plugin registry is null");
  if (options.mode) pipeline.set_mode(*options.mode);
  if (options.seed) pipeline.set_seed(*options.seed);
  if (options.duration)
    if (Status st = pipeline.set_duration(*options.duration); !st.ok()) return st.with_context("EngineOptions");
  // "default" runs on hardware_concurrency() threads unless the pipeline declares it.
  const bool default_set = pipeline.declares_default_executor();
  auto rt = engine_detail::Runtime::build(std::move(pipeline).release(), std::move(registry), default_set);
  if (!rt) return rt.status();
  auto impl = std::make_unique<Impl>();
  impl->rt = std::move(*rt);
  return std::unique_ptr<Engine>(new Engine(std::move(impl)));
}

namespace {
Result<std::shared_ptr<PluginRegistry>> make_registry(const EngineOptions& options) {
  auto reg = std::make_shared<PluginRegistry>();
  if (options.load_default_plugins) (void)reg->load_default_paths();  // refusals are listed by the registry
  for (const auto& dir : options.plugin_dirs) {
    Status st = reg->load_directory(dir);
    if (!st.ok()) return st.with_context("plugin_dirs");
  }
  return reg;
}
}  // namespace

Result<std::unique_ptr<Engine>> Engine::from_file(const std::string& path, EngineOptions options) {
  auto reg = make_registry(options);
  if (!reg) return reg.status();
  Diagnostics diags;
  auto spec = load_config_file(path, **reg, diags);
  if (!spec) {
    std::string text = diags.str();
    return Status(spec.status().code(), spec.status().message() + (text.empty() ? "" : "\n" + text));
  }
  return from_spec(std::move(*spec), *reg, std::move(options));
}

Result<std::unique_ptr<Engine>> Engine::from_string(const std::string& yaml, EngineOptions options) {
  auto reg = make_registry(options);
  if (!reg) return reg.status();
  Diagnostics diags;
  auto spec = load_config_string(yaml, "<string>", **reg, diags);
  if (!spec) {
    std::string text = diags.str();
    return Status(spec.status().code(), spec.status().message() + (text.empty() ? "" : "\n" + text));
  }
  return from_spec(std::move(*spec), *reg, std::move(options));
}

Status Engine::start() { return impl_->rt->start(); }
Status Engine::push(const std::string& node_port, Packet packet) { return impl_->rt->push(node_port, std::move(packet)); }
Status Engine::subscribe(const std::string& node_port, Subscriber callback) {
  return impl_->rt->subscribe(node_port, std::move(callback));
}
Status Engine::step() { return impl_->rt->step(); }
Status Engine::run_until(TimeNs t) { return impl_->rt->run_until(t); }
RunSummary Engine::run() { return impl_->rt->run(); }
void Engine::stop() { impl_->rt->stop(); }
void Engine::set_progress_callback(std::function<void(const Progress&)> cb, double every_wall_seconds) {
  impl_->rt->set_progress(std::move(cb), every_wall_seconds);
}
TimeNs Engine::now() const { return impl_->rt->now(); }
SchedulerMode Engine::mode() const { return impl_->rt->spec.mode; }
const PipelineSpec& Engine::spec() const { return impl_->rt->spec; }
RunSummary Engine::summary() const { return impl_->rt->summary(); }

}  // namespace mcdt
