// Graph::build: a validated PipelineSpec resolved to indices. validate_pipeline() has already
// reported every user error with its file:line; what it guarantees is asserted here.

#include "engine/graph.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace mcdt::engine_detail {

namespace {

/// An invariant of a validated spec does not hold: a bug in the caller (a spec that did
/// not go through validate_pipeline) or in the validator, never a user error.
void require(bool holds, const std::string& what) {
  if (holds) return;
  std::fprintf(stderr, "mcdt engine: the validated pipeline breaks an invariant: %s\n", what.c_str());
  std::abort();
}

template <class Defs>
int index_of(const Defs& defs, std::string_view name) {
  for (std::size_t i = 0; i < defs.size(); ++i)
    if (defs[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<ExecutorDef> resolve_executors(const PipelineSpec& spec) {
  std::vector<ExecutorDef> out{ExecutorDef{"default", std::nullopt, 1}};  // "default" first
  for (const auto& e : spec.executors) {
    const std::optional<int> req = requested_threads(spec, e);
    require(!req || *req >= 1, "executor '" + e.name + "' has fewer than one thread");
    if (e.name == "default") {
      out[0].requested_threads = req;
      continue;
    }
    require(index_of(out, e.name) < 0, "executor '" + e.name + "' is declared twice");
    out.push_back(ExecutorDef{e.name, req, req.value_or(1)});
  }
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  out[0].threads = out[0].requested_threads.value_or(hw);
  return out;
}

/// The policy of a port, from the first binding of it.
void configure_input(InputDef& p, const InputBinding& b, NodeDef& n, std::uint32_t index) {
  // A feedback edge is a non-triggering latest slot with a staleness bound, unless it is
  // a queue: then every packet counts and triggers (commands of N robots).
  if (b.feedback && b.policy != InputPolicy::kQueue) {
    p.kind = PortKind::kFeedback;
    p.max_staleness = b.max_staleness;
  } else {
    switch (b.policy) {
      case InputPolicy::kTrigger: p.kind = PortKind::kTrigger; break;
      case InputPolicy::kLatest: p.kind = PortKind::kLatest; break;
      case InputPolicy::kQueue:
        p.kind = PortKind::kQueue;
        p.overflow = b.overflow;
        p.capacity = std::max<std::size_t>(1, b.queue_size);
        break;
      case InputPolicy::kSync:
        p.kind = PortKind::kSync;
        p.capacity = std::max<std::size_t>(1, b.queue_size);
        n.sync_ports.push_back(index);
        n.sync_tolerance = std::max(n.sync_tolerance, b.sync_tolerance);
        break;
    }
  }
  p.triggers = p.kind == PortKind::kTrigger || p.kind == PortKind::kQueue || p.kind == PortKind::kSync;
}

}  // namespace

std::optional<int> requested_threads(const PipelineSpec& spec, const ExecutorSpec& executor) {
  if (executor.name != "default") return executor.threads;
  if (executor.mark.line > 0 || spec.file.empty()) return executor.threads;
  return std::nullopt;
}

int NodeDef::find_input(std::string_view port) const { return index_of(inputs, port); }
int NodeDef::find_output(std::string_view port) const { return index_of(outputs, port); }
int Graph::find_node(std::string_view name) const { return index_of(nodes_, name); }

Graph Graph::build(const PipelineSpec& spec, const PluginRegistry& registry) {
  Graph g;
  g.executors_ = resolve_executors(spec);
  for (std::uint32_t i = 0; i < spec.nodes.size(); ++i) {
    const NodeSpec& ns = spec.nodes[i];
    require(g.find_node(ns.name) < 0, "node name '" + ns.name + "' is used twice");
    const NodeDescriptor* desc = registry.find(ns.type);
    require(desc != nullptr, "node '" + ns.name + "': node type '" + ns.type + "' is not registered");
    g.add_node(spec, i, *desc);
  }
  std::vector<std::vector<std::uint32_t>> successors(spec.nodes.size());
  for (std::uint32_t i = 0; i < spec.nodes.size(); ++i) g.bind_inputs(i, successors);
  g.sort(successors);
  return g;
}

void Graph::add_node(const PipelineSpec& spec, std::uint32_t index, const NodeDescriptor& desc) {
  const NodeSpec& ns = spec.nodes[index];
  NodeDef n;
  n.index = index;
  n.name = ns.name;
  n.type = ns.type;
  n.robot_id = ns.robot_id;
  n.spec = &ns;
  n.seed = node_seed(spec.seed, ns.name);
  n.on_error = ns.on_error.value_or(spec.on_error);
  n.service_time = std::max<TimeNs>(0, ns.service_time);
  n.tick_hz = ns.tick_hz > 0.0 ? ns.tick_hz : 0.0;
  n.tick_offset = std::max<TimeNs>(0, ns.tick_offset);
  const int executor = index_of(executors_, ns.executor);
  require(executor >= 0, "node '" + ns.name + "' runs on undeclared executor '" + ns.executor + "'");
  n.executor = static_cast<std::uint32_t>(executor);
  for (const auto& ps : desc.inputs()) {
    InputDef in;
    in.name = ps.name;
    in.type = TypeId::parse(ps.type_id);
    n.inputs.push_back(std::move(in));
  }
  for (const auto& ps : desc.outputs()) n.outputs.push_back(OutputDef{ps.name, TypeId::parse(ps.type_id), {}});
  nodes_.push_back(std::move(n));
}

// The first binding of a port sets its policy; every non-external binding becomes an
// edge on its producer's output port.
void Graph::bind_inputs(std::uint32_t consumer, std::vector<std::vector<std::uint32_t>>& successors) {
  NodeDef& n = nodes_[consumer];
  std::vector<bool> configured(n.inputs.size(), false);
  for (const auto& b : n.spec->inputs) {
    const int pi = n.find_input(b.port);
    require(pi >= 0, "node '" + n.name + "' (" + n.type + ") has no input port '" + b.port + "'");
    InputDef& p = n.inputs[static_cast<std::size_t>(pi)];
    if (!configured[pi]) {
      configured[pi] = true;
      configure_input(p, b, n, static_cast<std::uint32_t>(pi));
    }
    if (b.external) {
      p.external = true;
      continue;
    }
    const int producer = find_node(b.from_node);
    require(producer >= 0, "node '" + n.name + "': input '" + b.port + "' reads from unknown node '" + b.from_node + "'");
    NodeDef& prod = nodes_[static_cast<std::size_t>(producer)];
    const int oi = prod.find_output(b.from_port);
    require(oi >= 0, "node '" + n.name + "': input '" + b.port + "' reads from missing output '" + b.from_node + "." +
                         b.from_port + "'");
    const bool feedback = b.feedback && b.policy != InputPolicy::kQueue;
    prod.outputs[static_cast<std::size_t>(oi)].edges.push_back(
        Edge{consumer, static_cast<std::uint32_t>(pi), b.accept, feedback});
    if (!b.feedback) successors[static_cast<std::size_t>(producer)].push_back(consumer);
  }
}

// Kahn's algorithm, ties by spec order; anything left in a cycle goes last.
void Graph::sort(const std::vector<std::vector<std::uint32_t>>& successors) {
  const std::size_t count = nodes_.size();
  std::vector<int> indegree(count, 0);
  for (const auto& v : successors)
    for (auto w : v) ++indegree[w];
  std::vector<bool> done(count, false);
  for (std::size_t round = 0; round < count; ++round) {
    std::size_t pick = count;
    for (std::size_t v = 0; v < count; ++v)
      if (!done[v] && indegree[v] == 0) {
        pick = v;
        break;
      }
    if (pick == count) break;
    done[pick] = true;
    order_.push_back(static_cast<std::uint32_t>(pick));
    for (auto w : successors[pick]) --indegree[w];
  }
  for (std::size_t v = 0; v < count; ++v)
    if (!done[v]) order_.push_back(static_cast<std::uint32_t>(v));
}

}  // namespace mcdt::engine_detail
