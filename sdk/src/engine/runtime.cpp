// Runtime: the engine's lifecycle (open in graph order, run, shutdown, close), the
// lookups of push() and subscribe(), and the run summary.

#include "engine/runtime.hpp"

#include <string_view>

#include "mcdt/diagnostics.hpp"

namespace mcdt::engine_detail {

Runtime::Runtime(PipelineSpec spec, std::shared_ptr<PluginRegistry> registry)
    : registry_(std::move(registry)),
      spec_(std::move(spec)),
      graph_(Graph::build(spec_, *registry_)),
      flow_(graph_, status_) {}

Result<std::unique_ptr<Runtime>> Runtime::build(PipelineSpec spec, std::shared_ptr<PluginRegistry> registry) {
  std::unique_ptr<Runtime> rt(new Runtime(std::move(spec), std::move(registry)));
  MCDT_RETURN_IF_ERROR(rt->flow_.create_nodes(*rt->registry_, rt->realtime()));
  rt->scheduler_ = rt->realtime() ? make_realtime_scheduler(rt->flow_, rt->progress_, rt->spec_.duration)
                                  : make_deterministic_scheduler(rt->flow_, rt->progress_, rt->spec_.duration);
  return rt;
}

Runtime::~Runtime() {
  status_.request_stop();
  if (scheduler_) (void)scheduler_->finish();
  close_nodes();
  // Release every packet before any node (their payloads may come from plugin code),
  // then the nodes, then the registry: libraries unload last.
  if (scheduler_) scheduler_->release_packets();
  flow_.release_packets();
  flow_.destroy_nodes();
  scheduler_.reset();
}

Status Runtime::start() {
  if (started_) return start_status_;
  started_ = true;
  progress_.wall_start = progress_.last = std::chrono::steady_clock::now();
  for (auto idx : graph_.order()) {
    NodeState& n = flow_.node(idx);
    Status st = n.instance->open(n.def.spec->params, n.context);
    if (!st.ok()) {
      start_status_ = Status(st.code(), "node '" + n.def.name + "' (" + n.def.type + "): open() failed: " + st.message());
      status_.halt(start_status_);
      return start_status_;
    }
    n.opened = true;
  }
  scheduler_->start();
  return OkStatus();
}

namespace {
struct Lookup {
  int node = -1;
  int input = -1;
  int output = -1;
};

template <class Defs>
std::vector<std::string> names_of(const Defs& defs) {
  std::vector<std::string> out;
  for (const auto& d : defs) out.push_back(d.name);
  return out;
}

Status unknown_port(const NodeDef& n, std::string_view port) {
  const std::vector<std::string> outs = names_of(n.outputs), ins = names_of(n.inputs);
  std::vector<std::string> ports = outs;
  ports.insert(ports.end(), ins.begin(), ins.end());
  return NotFound("node '" + n.name + "' (" + n.type + ") has no port '" + std::string(port) + "'" +
                  did_you_mean_hint(std::string(port), ports) + ". Outputs: " + (outs.empty() ? "none" : join_list(outs)) +
                  "; inputs: " + (ins.empty() ? "none" : join_list(ins)));
}

/// Resolves "node.port" without allocating on success (push() is on the app's hot path);
/// the error texts with their suggestions are built only on failure.
Status find_port(const Graph& g, const std::string& node_port, Lookup& out) {
  auto dot = node_port.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == node_port.size())
    return InvalidArgument("expected \"node.port\", got '" + node_port + "'");
  const std::string_view node(node_port.data(), dot);
  const std::string_view port(node_port.data() + dot + 1, node_port.size() - dot - 1);
  out.node = g.find_node(node);
  if (out.node < 0) {
    return NotFound("unknown node '" + std::string(node) + "' in '" + node_port + "'" +
                    did_you_mean_hint(std::string(node), names_of(g.nodes())));
  }
  const NodeDef& n = g.node(static_cast<std::uint32_t>(out.node));
  out.output = n.find_output(port);
  out.input = n.find_input(port);
  if (out.input < 0 && out.output < 0) return unknown_port(n, port);
  return OkStatus();
}

std::string external_inputs(const Graph& g) {
  std::vector<std::string> v;
  for (const auto& n : g.nodes())
    for (const auto& p : n.inputs)
      if (p.external) v.push_back(n.name + "." + p.name);
  return v.empty() ? std::string("none (mark an input binding `external: true`)") : join_list(v);
}
}  // namespace

Status Runtime::push(const std::string& node_port, Packet packet) {
  Lookup l;
  Status st = find_port(graph_, node_port, l);
  if (!st.ok()) return Status(st.code(), st.message() + ". External inputs: " + external_inputs(graph_));
  const NodeDef& n = graph_.node(static_cast<std::uint32_t>(l.node));
  if (l.input < 0 || !n.inputs[l.input].external)
    return FailedPrecondition("'" + node_port + "' is not an external input; push() feeds only inputs bound with "
                              "`external: true`. External inputs: " + external_inputs(graph_));
  const InputDef& p = n.inputs[l.input];
  if (packet.empty()) return InvalidArgument("push('" + node_port + "'): empty packet");
  if (!p.type.matches(packet.type()))
    return InvalidArgument("push('" + node_port + "'): packet is " + packet.type().id() + ", the port expects " +
                           p.type.id);
  if (finished_) return FailedPrecondition("push('" + node_port + "'): the run has finished");
  return scheduler_->push(flow_.node(n.index), static_cast<std::uint32_t>(l.input), std::move(packet), node_port);
}

Status Runtime::subscribe(const std::string& node_port, Engine::Subscriber cb) {
  if (!cb) return InvalidArgument("subscribe('" + node_port + "'): empty callback");
  if (!scheduler_->may_subscribe(started_))
    return FailedPrecondition("subscribe('" + node_port + "'): subscribe before start() in realtime mode");
  Lookup l;
  MCDT_RETURN_IF_ERROR(find_port(graph_, node_port, l));
  NodeState& n = flow_.node(static_cast<std::uint32_t>(l.node));
  if (l.output >= 0)
    n.output_subscribers[l.output].push_back(std::move(cb));
  else
    n.inputs[l.input].subscribers.push_back(std::move(cb));
  return OkStatus();
}

Status Runtime::step() {
  if (realtime()) return scheduler_->step();
  if (finished_) return FailedPrecondition("step(): the run has finished");
  MCDT_RETURN_IF_ERROR(start());
  return scheduler_->step();
}

Status Runtime::run_until(TimeNs t) {
  if (finished_) return FailedPrecondition("run_until(): the run has finished");
  MCDT_RETURN_IF_ERROR(start());
  scheduler_->run_until(t);
  return status_.status();
}

RunSummary Runtime::run() {
  if (finished_) return summary();
  if (start().ok()) scheduler_->run(spec_.duration);
  finish();
  return summary();
}

void Runtime::finish() {
  if (finished_) return;
  end_time_ = scheduler_->finish();
  close_nodes();
  wall_seconds_ = wall_elapsed();
  finished_ = true;
}

void Runtime::close_nodes() {
  for (auto idx : graph_.order()) {
    NodeState& n = flow_.node(idx);
    if (!n.opened) continue;
    n.opened = false;
    n.instance->close();
  }
}

void Runtime::set_progress(std::function<void(const Progress&)> cb, double every) {
  progress_.callback = std::move(cb);
  progress_.every = every > 0 ? every : 0.5;
}

double Runtime::wall_elapsed() const {
  return started_ ? progress_.elapsed(std::chrono::steady_clock::now()) : 0.0;
}

RunSummary Runtime::summary() const {
  RunSummary s;
  s.end_time = now();
  s.wall_seconds = finished_ ? wall_seconds_ : wall_elapsed();
  s.nodes.reserve(flow_.size());
  for (std::uint32_t i = 0; i < flow_.size(); ++i) {
    const NodeState& n = flow_.node(i);
    auto lock = scheduler_->lock_node(i);
    NodeStats ns;
    ns.name = n.def.name;
    ns.type = n.def.type;
    ns.runs = n.runs;
    ns.did_not_run = n.dnr;
    ns.errors = n.errors;
    ns.emitted = n.emitted;
    for (std::size_t p = 0; p < n.inputs.size(); ++p) {
      const InputState& in = n.inputs[p];
      ns.inputs.push_back(PortStats{n.def.inputs[p].name, in.received, in.dropped, in.stale});
    }
    ns.did_not_run_reasons = n.reasons.top(NodeStats::kTopReasons);
    s.nodes.push_back(std::move(ns));
  }
  s.status = status_.status();
  s.errors = status_.errors();
  return s;
}

}  // namespace mcdt::engine_detail
