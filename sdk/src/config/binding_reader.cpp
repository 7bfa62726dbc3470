// Reading one entry of a node's `inputs:`: its producers ("node.port", a list, "*/node.port"
// in the world) and its policy.
#include "config/pipeline_reader.hpp"

namespace mcdt::config_detail {
namespace {

const std::vector<std::string> kBindingKeys = {"from", "external", "policy", "size", "overflow", "tolerance_ms",
                                               "feedback", "max_staleness_ms", "accept"};
const Choices<InputPolicy> kPolicies = {{"trigger", InputPolicy::kTrigger},
                                        {"latest", InputPolicy::kLatest},
                                        {"queue", InputPolicy::kQueue},
                                        {"sync", InputPolicy::kSync}};
const Choices<OverflowAction> kOverflows = {{"drop_oldest", OverflowAction::kDropOldest},
                                            {"block", OverflowAction::kBlock}};
const Choices<RobotFilter> kFilters = {
    {"all", RobotFilter::kAll}, {"own", RobotFilter::kOwn}, {"others", RobotFilter::kOthers}};

using Producers = std::vector<std::pair<std::string, std::string>>;  ///< (qualified node, port)

/// Resolves "node.port" in a scope into producers; false (reported) when it cannot.
bool resolve_from(const ReadContext& c, const YAML::Node& at, const std::string& text, const Scope& s,
                  Producers& out, const About& about) {
  auto dot = text.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
    c.report(c.error_at(at).for_node(about.node, about.plugin).expecting("'<node>.<port>' (e.g. 'camera.frame')")
                 .but_got("'" + text + "'"));
    return false;
  }
  const std::string node = text.substr(0, dot), port = text.substr(dot + 1);
  if (node.rfind("*/", 0) != 0) {
    // "world/bus" and "mav2/detector" are already qualified.
    out.push_back({node.find('/') != std::string::npos ? node : s.prefix + node, port});
    return true;
  }
  if (!s.world || !s.robot_names) {
    c.report(c.error_at(at).for_node(about.node, about.plugin).about("'" + text + "'").saying(
        "the '*/' wildcard (fan-in from every robot) is only allowed in the world's nodes"));
    return false;
  }
  for (const auto& r : *s.robot_names) out.push_back({r + "/" + node.substr(2), port});
  if (s.robot_names->empty()) c.warning(at, "'" + text + "': the fleet has no robots", about.node, about.plugin);
  return true;
}

/// `from:` of a binding map: one producer or a list (fan-in sharing the binding's policy).
bool read_from(const ReadContext& c, const YAML::Node& x, const std::string& what, const Scope& s, Producers& out,
               const About& about) {
  std::vector<YAML::Node> items;
  if (x.IsSequence()) {
    if (x.size() == 0)
      c.report(c.error_at(x).for_node(about.node, about.plugin).about(what + ": from").saying("empty list of producers"));
    for (std::size_t k = 0; k < x.size(); ++k) items.push_back(x[k]);
  } else {
    items.push_back(x);
  }
  for (const auto& item : items) {
    auto t = get_string(c, item, what + ": from", about);
    if (!t || !resolve_from(c, item, *t, s, out, about)) return false;
  }
  return true;
}

/// An option that applies to one policy only: reports it under another.
bool only_for(const ReadContext& c, const YAML::Node& x, const InputBinding& b, InputPolicy policy,
              const std::string& key, const std::string& what, const About& about) {
  if (b.policy == policy) return true;
  c.report(c.error_at(x).for_node(about.node, about.plugin).about(what).saying(
      "'" + key + "' only applies to `policy: " + to_string(policy) + "`"));
  return false;
}

/// policy, size, overflow, tolerance_ms, max_staleness_ms, accept, feedback. Returns
/// whether a policy was given.
bool read_policy(const ReadContext& c, const YAML::Node& v, const std::string& what, InputBinding& b,
                 const About& about) {
  if (auto x = v["feedback"])
    if (auto f = get_bool(c, x, what + ": feedback", about)) b.feedback = *f;
  bool given = false;
  if (auto x = v["policy"]) {
    if (auto p = get_enum(c, x, what + ": policy", kPolicies, about)) {
      b.policy = *p;
      given = true;
    }
  }
  if (auto x = v["size"])
    if (only_for(c, x, b, InputPolicy::kQueue, "size", what, about))
      if (auto n = get_int(c, x, what + ": size", 1, about)) b.queue_size = static_cast<std::size_t>(*n);
  if (auto x = v["overflow"])
    if (only_for(c, x, b, InputPolicy::kQueue, "overflow", what, about))
      if (auto o = get_enum(c, x, what + ": overflow", kOverflows, about)) b.overflow = *o;
  if (auto x = v["tolerance_ms"])
    if (only_for(c, x, b, InputPolicy::kSync, "tolerance_ms", what, about))
      if (auto t = get_number(c, x, what + ": tolerance_ms", 0, false, about)) b.sync_tolerance = from_millis(*t);
  if (auto x = v["max_staleness_ms"])
    if (auto t = get_number(c, x, what + ": max_staleness_ms", 0, false, about)) b.max_staleness = from_millis(*t);
  if (auto x = v["accept"])
    if (auto a = get_enum(c, x, what + ": accept", kFilters, about)) b.accept = *a;
  return given;
}

/// A binding written as a map: returns false (reported) when it gives no usable producer.
bool read_binding_map(const ReadContext& c, const YAML::Node& v, const std::string& what, const Scope& s,
                      InputBinding& b, Producers& producers, bool& policy_given, const About& about) {
  check_keys(c, v, kBindingKeys, what + " of node '" + about.node + "'", about);
  if (auto x = v["external"])
    if (auto e = get_bool(c, x, what + ": external", about)) b.external = *e;
  if (auto x = v["from"]) {
    if (!read_from(c, x, what, s, producers, about)) return false;
  } else if (!b.external) {
    c.report(c.error_at(v).for_node(about.node, about.plugin).about(what).expecting(
        "`from: <node>.<port>` or `external: true`"));
    return false;
  }
  if (b.external && v["from"]) {
    c.report(c.error_at(v["from"]).for_node(about.node, about.plugin).about(what).saying(
        "an external input cannot also have `from`"));
    return false;
  }
  policy_given = read_policy(c, v, what, b, about);
  return true;
}

}  // namespace

void read_binding(const ReadContext& c, const YAML::Node& v, const std::string& port, const Scope& s,
                  NodeSpec& ns, const NodeDescriptor* d) {
  const About about{ns.name, ns.type};
  const std::string what = "input '" + port + "'";
  InputBinding b;
  b.port = port;
  b.mark = c.mark(v);
  Producers producers;
  bool policy_given = false;
  if (v.IsScalar()) {
    if (!resolve_from(c, v, v.Scalar(), s, producers, about)) return;
  } else if (v.IsMap()) {
    if (!read_binding_map(c, v, what, s, b, producers, policy_given, about)) return;
  } else {
    c.report(c.error_at(v).for_node(ns.name, ns.type).about(what).expecting(
        "'<node>.<port>', a list of them, or a map {from: ..., policy: ...}").but_got(kind_of(v)));
    return;
  }
  if (!policy_given) {
    // Default: the node type's first declared input triggers, the others are latest.
    const bool first = d && !d->inputs().empty() && d->inputs().front().name == port;
    b.policy = (first && !b.feedback) ? InputPolicy::kTrigger : InputPolicy::kLatest;
  }
  if (b.external) {
    ns.inputs.push_back(b);
    return;
  }
  for (const auto& [node, from_port] : producers) {
    InputBinding copy = b;
    copy.from_node = node;
    copy.from_port = from_port;
    ns.inputs.push_back(copy);
  }
}

}  // namespace mcdt::config_detail
