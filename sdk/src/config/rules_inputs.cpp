// Validation rules about inputs: declared ports, existing producers and outputs, matching
// message types, consistent policies, required ports connected.
#include <algorithm>

#include "config/validate_rules.hpp"

namespace mcdt::config_detail {
namespace {

std::vector<std::string> port_names(const std::vector<PortSpec>& ports) {
  std::vector<std::string> out;
  for (const auto& p : ports) out.push_back(p.name);
  return out;
}

/// "'in' (mcdt.Scalar/1)" for each port.
std::vector<std::string> described_ports(const std::vector<PortSpec>& ports) {
  std::vector<std::string> out;
  for (const auto& p : ports) out.push_back("'" + p.name + "' (" + p.type_id + ")");
  return out;
}

/// The name of `target` as seen from `from`: drops a shared "robot/" prefix, so messages
/// read like the file the user wrote.
std::string relative_name(const std::string& target, const std::string& from) {
  auto slash = from.find('/');
  if (slash == std::string::npos) return target;
  const std::string prefix = from.substr(0, slash + 1);
  if (target.compare(0, prefix.size(), prefix) == 0 && prefix != "world/") return target.substr(prefix.size());
  return target;
}

struct Binding {
  const NodeSpec& node;
  const InputBinding& b;
  SourceMark mark;
  Diagnostic error() const { return Diagnostic::error(mark).for_node(node.name, node.type).about("input '" + b.port + "'"); }
};

/// Numbers and flags of the binding that must agree with its policy.
void check_policy(Validation& v, const Binding& x) {
  const InputBinding& b = x.b;
  if (b.policy == InputPolicy::kQueue && b.queue_size < 1) v.found.add(x.error().saying("queue size must be >= 1"));
  if (b.policy == InputPolicy::kSync && b.sync_tolerance < 0)
    v.found.add(x.error().saying("sync tolerance must be >= 0"));
  if (b.max_staleness && *b.max_staleness < 0) v.found.add(x.error().saying("max_staleness must be >= 0"));
  if (b.feedback && b.policy != InputPolicy::kLatest && b.policy != InputPolicy::kQueue)
    v.found.add(x.error().saying("a feedback edge is latest (never triggers) or queue (every packet triggers, none "
                                 "is lost)").but_got(to_string(b.policy)));
}

void report_unknown_producer(Validation& v, const Binding& x) {
  const std::string& self = x.node.name;
  std::vector<std::string> known;
  for (const auto& other : v.spec.nodes) {
    const std::string rel = relative_name(other.name, self);
    if (std::find(known.begin(), known.end(), rel) == known.end()) known.push_back(rel);
  }
  const std::string shown = relative_name(x.b.from_node, self);
  Diagnostic d = x.error().saying("unknown node '" + shown + "' in '" + shown + "." + x.b.from_port + "'");
  d.suggest(shown, known);
  if (shown.rfind("world/", 0) == 0 && self.find('/') == std::string::npos)
    d.with_note("'world/...' nodes exist only when this pipeline is a robot of a fleet file; validate the fleet "
                "file instead");
  v.found.add(d);
}

/// The producer's side of an edge; records the edge for the cycle check.
void check_producer(Validation& v, const Binding& x, std::size_t consumer, const PortSpec* in) {
  const InputBinding& b = x.b;
  auto pit = v.index.find(b.from_node);
  if (pit == v.index.end()) return report_unknown_producer(v, x);
  const NodeDescriptor* pd = v.types[pit->second];
  if (!pd) return;  // the producer's type is unknown: reported already
  const std::string shown = relative_name(b.from_node, x.node.name);
  const PortSpec* out = pd->find_output(b.from_port);
  if (!out) {
    v.found.add(x.error().saying("node '" + shown + "' (" + pd->type_name() + ") has no output '" + b.from_port + "'")
                    .suggest(b.from_port, port_names(pd->outputs()))
                    .listing("Its outputs", described_ports(pd->outputs())));
    return;
  }
  if (in && in->type_id != out->type_id)
    v.found.add(Diagnostic::error(x.mark).for_node(x.node.name, x.node.type)
                    .saying("input '" + b.port + "' expects " + in->type_id + " but '" + shown + "." + b.from_port +
                            "' produces " + out->type_id + ": port types do not match"));
  if (!b.feedback) v.successors[pit->second].push_back(consumer);
}

void check_binding(Validation& v, std::size_t i, const InputBinding& b,
                   std::map<std::string, const InputBinding*>& first_binding) {
  const NodeSpec& n = v.spec.nodes[i];
  const NodeDescriptor* d = v.types[i];
  const Binding x{n, b, b.mark.line ? b.mark : n.mark};
  const PortSpec* in = d ? d->find_input(b.port) : nullptr;
  if (d && !in)
    v.found.add(Diagnostic::error(x.mark).for_node(n.name, n.type).saying("unknown input port '" + b.port + "'")
                    .suggest(b.port, port_names(d->inputs()))
                    .listing("Inputs of '" + n.type + "'", described_ports(d->inputs())));
  auto [first, inserted] = first_binding.emplace(b.port, &b);
  if (!inserted && first->second->policy != b.policy)
    v.found.add(Diagnostic::warning(x.mark).for_node(n.name, n.type).about("input '" + b.port + "'")
                    .saying(std::string("fan-in bindings disagree on policy (") + to_string(first->second->policy) +
                            " vs " + to_string(b.policy) + "); the first binding's policy applies"));
  check_policy(v, x);
  if (b.external) {
    if (!b.from_node.empty()) v.found.add(x.error().saying("an external input cannot also have a producer ('from')"));
    return;
  }
  if (b.from_node.empty()) {
    v.found.add(x.error().saying("no producer given").expecting("`from: <node>.<port>` or `external: true`"));
    return;
  }
  check_producer(v, x, i, in);
}

}  // namespace

void check_inputs(Validation& v) {
  v.successors.assign(v.spec.nodes.size(), {});
  for (std::size_t i = 0; i < v.spec.nodes.size(); ++i) {
    if (!v.is_first(i)) continue;
    const NodeSpec& n = v.spec.nodes[i];
    std::map<std::string, const InputBinding*> first_binding;
    for (const auto& b : n.inputs) check_binding(v, i, b, first_binding);
    if (!v.types[i]) continue;
    for (const auto& port : v.types[i]->inputs()) {
      if (port.optional || first_binding.count(port.name)) continue;
      v.found.add(Diagnostic::error(n.mark).for_node(n.name, n.type)
                      .saying("input port '" + port.name + "' (" + port.type_id + ") is not connected")
                      .with_fix("add `inputs: {" + port.name + ": <node>.<port>}`, or `{external: true}` if the app "
                                "pushes it"));
    }
  }
}

}  // namespace mcdt::config_detail
