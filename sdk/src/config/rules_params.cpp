// Validation rules about parameters: known names, types and ranges, required ones; the
// defaults of the others are filled in.
#include "config/validate_rules.hpp"

namespace mcdt::config_detail {
namespace {

/// Where a parameter's key (or value) is written; the node when unknown.
const SourceMark& param_mark(const NodeSpec& n, const std::string& name, bool key) {
  auto it = n.marks.params.find(name);
  if (it == n.marks.params.end()) return n.mark;
  return or_else(key ? it->second.key : it->second.value, n.mark);
}

void check_node_params(Validation& v, NodeSpec& n, const NodeDescriptor& d) {
  std::vector<std::string> declared;
  for (const auto& p : d.params()) declared.push_back(p.name);
  std::map<std::string, ParamValue> out;
  for (const auto& [name, value] : n.params.values()) {
    const ParamSpec* ps = d.find_param(name);
    if (!ps) {
      Diagnostic e = Diagnostic::error(param_mark(n, name, true)).for_node(n.name, n.type)
                         .saying("unknown parameter '" + name + "'").suggest(name, declared);
      if (declared.empty())
        e.with_note("This node type has no parameters");
      else
        e.listing("Parameters of '" + n.type + "'", declared);
      v.found.add(e);
      continue;
    }
    auto checked = check_param(*ps, value);
    if (auto* e = std::get_if<ParamError>(&checked)) {
      v.found.add(Diagnostic::error(param_mark(n, name, false)).for_node(n.name, n.type)
                      .about("parameter '" + name + "'").expecting(e->expected).but_got(e->got));
      continue;
    }
    out[name] = std::get<ParamValue>(checked);
  }
  for (const auto& ps : d.params()) {
    if (n.params.has(ps.name)) continue;
    if (ps.default_value) {
      out[ps.name] = *ps.default_value;
      continue;
    }
    const std::string doc = ps.description.empty() ? "" : " (" + ps.description + ")";
    v.found.add(Diagnostic::error(n.mark).for_node(n.name, n.type)
                    .saying("missing required parameter '" + ps.name + "' of type " + to_string(ps.type) + doc)
                    .with_fix("add it under `params:`"));
  }
  n.params = Params(std::move(out));
}

}  // namespace

void check_params(Validation& v) {
  for (std::size_t i = 0; i < v.spec.nodes.size(); ++i)
    if (v.types[i]) check_node_params(v, v.spec.nodes[i], *v.types[i]);
}

}  // namespace mcdt::config_detail
