// apply_overrides: the one place where "<node>.<param>" settings reach a node.
#include "config/overrides.hpp"

#include "config/validate_rules.hpp"

namespace mcdt::config_detail {
namespace {

struct Setting {
  YAML::Node key, value;
  std::string node;  ///< as written: "det", "mav1/rx", "*/bias"
  std::string what;  ///< "plugin" or a parameter name
};

std::string subject(const Setting& s, const OverrideTarget& t) { return "override '" + s.key.Scalar() + "'" + t.context; }

std::string shown(const NodeSpec& n, const OverrideTarget& t) { return n.name.substr(t.prefix.size()); }

/// The nodes a setting names: "<prefix>node" exactly, or for "*/node" every robot's node.
std::vector<NodeSpec*> targets(const std::string& pattern, const OverrideTarget& t) {
  std::vector<NodeSpec*> out;
  const bool every_robot = t.overlay && pattern.rfind("*/", 0) == 0;
  for (auto& n : *t.nodes) {
    if (!every_robot) {
      if (n.name == t.prefix + pattern) out.push_back(&n);
      continue;
    }
    auto slash = n.name.find('/');
    if (slash != std::string::npos && n.name.compare(0, slash, "world") != 0 &&
        n.name.substr(slash + 1) == pattern.substr(2))
      out.push_back(&n);
  }
  return out;
}

/// The named nodes, or none (reported, with the names that exist).
std::vector<NodeSpec*> find_targets(const ReadContext& c, const Setting& s, const OverrideTarget& t) {
  auto out = targets(s.node, t);
  if (!out.empty()) return out;
  std::vector<std::string> names;
  for (const auto& n : *t.nodes) names.push_back(shown(n, t));
  c.report(c.error_at(s.key).about(subject(s, t)).saying("unknown node '" + s.node + "' in " + t.file).suggest(
      s.node, names).listing("Its nodes", names));
  return out;
}

void change_type(const ReadContext& c, const Setting& s, const PluginRegistry& registry, const OverrideTarget& t) {
  auto nodes = find_targets(c, s, t);
  if (nodes.empty()) return;
  auto type = get_string(c, s.value, subject(s, t));
  if (!type) return;
  if (!registry.find(*type)) {
    c.report(unknown_type(c.mark(s.value), *type, registry));
    return;
  }
  for (NodeSpec* n : nodes) {
    n->type = *type;
    n->params = Params();  // the new type's defaults
    n->marks.params.clear();
    n->marks.plugin = c.mark(s.value);
  }
}

/// Sets the parameter on one node; false (reported) when it cannot.
bool set_param(const ReadContext& c, const Setting& s, NodeSpec& n, const PluginRegistry& registry,
               const OverrideTarget& t) {
  const NodeDescriptor* d = registry.find(n.type);
  const ParamSpec* ps = d ? d->find_param(s.what) : nullptr;
  if (d && !ps) {
    std::vector<std::string> declared;
    for (const auto& p : d->params()) declared.push_back(p.name);
    Diagnostic e = c.error_at(s.key).for_node(n.name, n.type).about(subject(s, t)).saying(
        "node '" + shown(n, t) + "' (" + n.type + ") has no parameter '" + s.what + "'");
    e.suggest(s.what, declared);
    if (!declared.empty()) e.listing("Its parameters", declared);
    c.report(e);
    return false;
  }
  auto v = to_param(c, s.value, ps, s.what, {n.name, n.type});
  if (!v) return false;
  if (ps) {  // an unknown type is reported by validation; its value waits for it
    auto checked = check_param(*ps, *v);
    if (auto* e = std::get_if<ParamError>(&checked)) {
      c.report(c.error_at(s.value).for_node(n.name, n.type).about("parameter '" + s.what + "'").expecting(
          e->expected).but_got(e->got));
      return false;
    }
    v = std::get<ParamValue>(checked);
  }
  n.params.set(s.what, *v);
  n.marks.params[s.what] = ParamMark{c.mark(s.key), c.mark(s.value)};
  return true;
}

}  // namespace

void apply_overrides(const ReadContext& c, const YAML::Node& map, const PluginRegistry& registry,
                     OverrideTarget& target) {
  std::vector<Setting> type_changes, param_sets;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string key = it->first.Scalar();
    const auto dot = key.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == key.size()) {
      c.report(c.error_at(it->first).about("override '" + key + "'" + target.context).expecting(
          target.overlay ? "\"<node>.<param>\" or \"<node>.plugin\"" : "\"<node>.<param>\""));
      continue;
    }
    Setting s{it->first, it->second, key.substr(0, dot), key.substr(dot + 1)};
    (target.overlay && s.what == "plugin" ? type_changes : param_sets).push_back(s);
  }
  for (const auto& s : type_changes) change_type(c, s, registry, target);
  for (const auto& s : param_sets)
    for (NodeSpec* n : find_targets(c, s, target))
      if (!set_param(c, s, *n, registry, target)) break;  // the same value fails the same way on every robot
}

}  // namespace mcdt::config_detail
