// validate_spec: graph-level checks of a PipelineSpec against the plugins' descriptors.
//
// Used for specs from YAML (the loader passes marks for precise file:line:col) and for
// specs built in code (Engine::from_spec). Every problem is reported; nothing stops at
// the first error. On success the spec's parameters are normalised with defaults filled in.

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "config/validate_internal.hpp"
#include "mcdt/config.hpp"
#include "mcdt/plugin_host.hpp"

namespace mcdt {
namespace config_detail {

std::string tidy(std::string m) {
  // "did you mean 'x'?" followed by ". More text" reads better as "? More text".
  for (std::size_t pos; (pos = m.find("?. ")) != std::string::npos;) m.replace(pos, 3, "? ");
  return m;
}

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (!alpha(s[0])) return false;
  for (char c : s)
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  return true;
}

namespace {

std::string file_stem(const std::string& path) {
  auto slash = path.find_last_of('/');
  std::string f = slash == std::string::npos ? path : path.substr(slash + 1);
  auto dot = f.find('.');
  if (dot != std::string::npos) f = f.substr(0, dot);
  if (f.rfind("lib", 0) == 0) f = f.substr(3);
  return f;
}

std::vector<std::string> port_names(const std::vector<PortSpec>& ports) {
  std::vector<std::string> out;
  for (const auto& p : ports) out.push_back(p.name);
  return out;
}

std::string list_ports(const std::vector<PortSpec>& ports) {
  if (ports.empty()) return "none";
  std::vector<std::string> out;
  for (const auto& p : ports) out.push_back("'" + p.name + "' (" + p.type_id + ")");
  return join_list(out);
}

bool valid_node_name(const std::string& name) {
  // Qualified names are '/'-separated identifiers: "mav1/detector", "world/bus".
  std::size_t start = 0;
  while (true) {
    auto slash = name.find('/', start);
    std::string seg = name.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (!is_identifier(seg)) return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

/// The name of `target` as seen from `from`: drops a shared "robot/" prefix, so messages
/// read like the file the user wrote.
std::string relative_name(const std::string& target, const std::string& from) {
  auto slash = from.find('/');
  if (slash == std::string::npos) return target;
  std::string prefix = from.substr(0, slash + 1);
  if (target.compare(0, prefix.size(), prefix) == 0 && prefix != "world/") return target.substr(prefix.size());
  return target;
}

}  // namespace

std::string unknown_type_message(const std::string& type, const PluginRegistry& registry) {
  auto known = registry.node_types();
  std::string msg = "unknown node type '" + type + "'" + did_you_mean_hint(type, known);
  if (known.empty())
    msg += ". No node types are registered: no plugin was loaded (check plugin_paths: in the file, "
           "--plugin-path or $MCDT_PLUGIN_PATH)";
  else
    msg += ". Known node types: " + join_list(known);
  const auto& refused = registry.refusals();
  if (!refused.empty()) {
    // A refused library whose file name resembles the type is the likely culprit.
    std::vector<std::string> likely, others;
    for (const auto& r : refused) {
      std::string stem = file_stem(r.path);
      bool match = stem.find(type) != std::string::npos || type.find(stem) != std::string::npos ||
                   (!stem.empty() && !did_you_mean(type, {stem}).empty());
      (match ? likely : others).push_back(r.path + " (" + r.reason.message() + ")");
    }
    if (!likely.empty())
      msg += ". It may come from a library that was refused: " + join_list(likely, "; ");
    else if (others.size() <= 5)
      msg += ". Refused libraries that might have provided it: " + join_list(others, "; ");
    else
      msg += ". " + std::to_string(others.size()) + " libraries were refused (see `mcdt plugins`)";
  }
  return msg;
}

Status validate_spec_impl(PipelineSpec& spec, const PluginRegistry& registry, Diagnostics& diags,
                          const ValidateHints* hints) {
  Diagnostics local;
  const SourceMark file_mark{spec.file, 0, 0};

  auto hint_type_mark = [&](const NodeSpec& n) {
    if (hints) {
      auto it = hints->type_marks.find(n.name);
      if (it != hints->type_marks.end()) return it->second;
    }
    return n.mark;
  };
  auto hint_param_mark = [&](const NodeSpec& n, const std::string& p, bool key) -> SourceMark {
    if (hints) {
      auto it = hints->param_marks.find(n.name);
      if (it != hints->param_marks.end()) {
        auto jt = it->second.find(p);
        if (jt != it->second.end()) return key ? jt->second.key : jt->second.value;
      }
    }
    return n.mark;
  };
  auto hint_exec_mark = [&](const NodeSpec& n) {
    if (hints) {
      auto it = hints->executor_marks.find(n.name);
      if (it != hints->executor_marks.end()) return it->second;
    }
    return n.mark;
  };

  // --- run-level numbers ---
  if (spec.duration && *spec.duration <= 0)
    local.error(file_mark, "duration must be positive, got " + std::to_string(seconds(*spec.duration)) + " s");

  // --- executors ---
  std::set<std::string> exec_names;
  for (const auto& e : spec.executors) {
    if (!is_identifier(e.name))
      local.error(e.mark.line ? e.mark : file_mark,
                  "executor name '" + e.name + "' is not valid: expected [A-Za-z_][A-Za-z0-9_]*");
    if (!exec_names.insert(e.name).second)
      local.error(e.mark.line ? e.mark : file_mark, "duplicate executor '" + e.name + "'");
    if (e.threads < 1)
      local.error(e.mark.line ? e.mark : file_mark,
                  "executor '" + e.name + "': threads must be >= 1, got " + std::to_string(e.threads));
  }
  if (!exec_names.count("default")) {
    spec.executors.insert(spec.executors.begin(), ExecutorSpec{"default", 1, {}});
    exec_names.insert("default");
  }
  std::vector<std::string> exec_list(exec_names.begin(), exec_names.end());

  // --- nodes: names, types, executors, numbers, parameters ---
  std::map<std::string, std::size_t> index;
  std::vector<std::string> all_names;
  std::vector<const NodeDescriptor*> descs(spec.nodes.size(), nullptr);
  for (std::size_t i = 0; i < spec.nodes.size(); ++i) {
    NodeSpec& n = spec.nodes[i];
    if (!valid_node_name(n.name)) {
      local.error(n.mark, "node name '" + n.name + "' is not valid: expected [A-Za-z_][A-Za-z0-9_]*", n.name,
                  n.type);
    }
    if (index.count(n.name)) {
      const auto& first = spec.nodes[index[n.name]];
      const std::string where = first.mark.str();
      local.error(n.mark,
                  "duplicate node name '" + n.name + "'" + (where.empty() ? "" : " (first defined at " + where + ")") +
                      "; node names must be unique",
                  n.name, n.type);
      continue;
    }
    index[n.name] = i;
    all_names.push_back(n.name);

    if (!exec_names.count(n.executor))
      local.error(hint_exec_mark(n),
                  "unknown executor '" + n.executor + "'" + did_you_mean_hint(n.executor, exec_list) +
                      ". Declared executors: " + join_list(exec_list) + " (declare it under `executors:`)",
                  n.name, n.type);
    if (!std::isfinite(n.tick_hz) || n.tick_hz < 0)
      local.error(n.mark, "tick_hz must be a finite number >= 0, got " + std::to_string(n.tick_hz), n.name,
                  n.type);
    if (n.tick_offset < 0) local.error(n.mark, "tick_offset must be >= 0", n.name, n.type);
    if (n.service_time < 0) local.error(n.mark, "service_time must be >= 0", n.name, n.type);

    const NodeDescriptor* d = registry.find(n.type);
    if (n.type.empty()) {
      auto known = registry.node_types();
      local.error(n.mark, "missing `plugin:`: which node type to run. Known node types: " +
                              (known.empty() ? std::string("none (no plugin loaded)") : join_list(known)),
                  n.name);
      continue;
    }
    if (!d) {
      local.error(hint_type_mark(n), unknown_type_message(n.type, registry), n.name, n.type);
      continue;
    }
    descs[i] = d;

    // Parameters: unknown names, types and ranges, required ones, defaults.
    std::vector<std::string> declared;
    for (const auto& p : d->params()) declared.push_back(p.name);
    std::map<std::string, ParamValue> out;
    for (const auto& [pname, pvalue] : n.params.values()) {
      const ParamSpec* ps = d->find_param(pname);
      if (!ps) {
        local.error(hint_param_mark(n, pname, true),
                    "unknown parameter '" + pname + "'" + did_you_mean_hint(pname, declared) +
                        (declared.empty() ? ". This node type has no parameters"
                                          : ". Parameters of '" + n.type + "': " + join_list(declared)),
                    n.name, n.type);
        continue;
      }
      auto checked = check_param(*ps, pvalue);
      if (auto* err = std::get_if<std::string>(&checked)) {
        local.error(hint_param_mark(n, pname, false), "parameter '" + pname + "' " + *err, n.name, n.type);
        continue;
      }
      out[pname] = std::get<ParamValue>(checked);
    }
    for (const auto& ps : d->params()) {
      if (n.params.has(ps.name)) continue;
      if (ps.default_value) {
        out[ps.name] = *ps.default_value;
      } else {
        std::string expected = ps.doc.empty() ? "" : " (" + ps.doc + ")";
        local.error(n.mark,
                    "missing required parameter '" + ps.name + "' of type " + to_string(ps.type) + expected +
                        "; add it under `params:`",
                    n.name, n.type);
      }
    }
    n.params = Params(std::move(out));
  }

  // --- inputs: ports, producers, types, policies, required connections ---
  // adjacency over non-feedback edges: producer -> consumers
  std::vector<std::vector<std::size_t>> succ(spec.nodes.size());
  for (std::size_t i = 0; i < spec.nodes.size(); ++i) {
    NodeSpec& n = spec.nodes[i];
    if (index.count(n.name) == 0 || index[n.name] != i) continue;  // duplicate
    const NodeDescriptor* d = descs[i];
    std::map<std::string, const InputBinding*> first_binding;
    for (const auto& b : n.inputs) {
      const SourceMark bm = b.mark.line ? b.mark : n.mark;
      const PortSpec* in = nullptr;
      if (d) {
        in = d->find_input(b.port);
        if (!in) {
          local.error(bm,
                      "unknown input port '" + b.port + "'" + did_you_mean_hint(b.port, port_names(d->inputs())) +
                          ". Inputs of '" + n.type + "': " + list_ports(d->inputs()),
                      n.name, n.type);
        }
      }
      auto [fit, inserted] = first_binding.emplace(b.port, &b);
      if (!inserted && fit->second->policy != b.policy)
        local.warning(bm,
                      "input '" + b.port + "': fan-in bindings disagree on policy (" +
                          to_string(fit->second->policy) + " vs " + to_string(b.policy) +
                          "); the first binding's policy applies",
                      n.name, n.type);
      if (b.policy == InputPolicy::kQueue && b.queue_size < 1)
        local.error(bm, "input '" + b.port + "': queue size must be >= 1", n.name, n.type);
      if (b.policy == InputPolicy::kSync && b.sync_tolerance < 0)
        local.error(bm, "input '" + b.port + "': sync tolerance must be >= 0", n.name, n.type);
      if (b.max_staleness && *b.max_staleness < 0)
        local.error(bm, "input '" + b.port + "': max_staleness must be >= 0", n.name, n.type);
      if (b.feedback && b.policy != InputPolicy::kLatest && b.policy != InputPolicy::kQueue)
        local.error(bm,
                    "input '" + b.port + "': a feedback edge is latest (never triggers) or queue (every packet "
                        "triggers, none is lost); got " + to_string(b.policy),
                    n.name, n.type);
      if (b.external) {
        if (!b.from_node.empty())
          local.error(bm, "input '" + b.port + "': an external input cannot also have a producer ('from')",
                      n.name, n.type);
        continue;
      }
      if (b.from_node.empty()) {
        local.error(bm, "input '" + b.port + "': no producer given; expected `from: <node>.<port>` or `external: true`",
                    n.name, n.type);
        continue;
      }
      auto pit = index.find(b.from_node);
      if (pit == index.end()) {
        std::vector<std::string> rel;
        for (const auto& nm : all_names) rel.push_back(relative_name(nm, n.name));
        for (const auto& other : spec.nodes)
          if (std::find(rel.begin(), rel.end(), relative_name(other.name, n.name)) == rel.end())
            rel.push_back(relative_name(other.name, n.name));
        std::string shown = relative_name(b.from_node, n.name);
        local.error(bm,
                    "input '" + b.port + "': unknown node '" + shown + "' in '" + shown + "." + b.from_port +
                        "'" + did_you_mean_hint(shown, rel) +
                        (shown.rfind("world/", 0) == 0 && n.name.find('/') == std::string::npos
                             ? ". 'world/...' nodes exist only when this pipeline is a robot of a fleet file; "
                               "validate the fleet file instead"
                             : ""),
                    n.name, n.type);
        continue;
      }
      const std::size_t p = pit->second;
      const NodeDescriptor* pd = descs[p];
      if (!pd) continue;  // producer's type unknown: reported already
      const PortSpec* out = pd->find_output(b.from_port);
      const std::string shown = relative_name(b.from_node, n.name);
      if (!out) {
        local.error(bm,
                    "input '" + b.port + "': node '" + shown + "' (" + pd->type_name() + ") has no output '" +
                        b.from_port + "'" + did_you_mean_hint(b.from_port, port_names(pd->outputs())) +
                        ". Its outputs: " + list_ports(pd->outputs()),
                    n.name, n.type);
        continue;
      }
      if (in && in->type_id != out->type_id)
        local.error(bm,
                    "input '" + b.port + "' expects " + in->type_id + " but '" + shown + "." + b.from_port +
                        "' produces " + out->type_id + ": port types do not match",
                    n.name, n.type);
      if (!b.feedback) succ[p].push_back(i);
    }
    if (d) {
      for (const auto& port : d->inputs()) {
        if (port.optional || first_binding.count(port.name)) continue;
        local.error(n.mark,
                    "input port '" + port.name + "' (" + port.type_id + ") is not connected; add `inputs: {" +
                        port.name + ": <node>.<port>}`, or `{external: true}` if the app pushes it",
                    n.name, n.type);
      }
    }
  }

  // --- cycles not broken by feedback edges (Tarjan's strongly connected components) ---
  {
    const std::size_t N = spec.nodes.size();
    std::vector<int> idx(N, -1), low(N, 0);
    std::vector<bool> on(N, false);
    std::vector<std::size_t> stack;
    int counter = 0;
    std::vector<std::vector<std::size_t>> sccs;
    std::function<void(std::size_t)> strong = [&](std::size_t v) {
      idx[v] = low[v] = counter++;
      stack.push_back(v);
      on[v] = true;
      for (std::size_t w : succ[v]) {
        if (idx[w] < 0) {
          strong(w);
          low[v] = std::min(low[v], low[w]);
        } else if (on[w]) {
          low[v] = std::min(low[v], idx[w]);
        }
      }
      if (low[v] == idx[v]) {
        std::vector<std::size_t> comp;
        std::size_t w;
        do {
          w = stack.back();
          stack.pop_back();
          on[w] = false;
          comp.push_back(w);
        } while (w != v);
        bool self = std::find(succ[v].begin(), succ[v].end(), v) != succ[v].end();
        if (comp.size() > 1 || self) sccs.push_back(comp);
      }
    };
    for (std::size_t v = 0; v < N; ++v)
      if (idx[v] < 0) strong(v);
    for (auto& comp : sccs) {
      std::sort(comp.begin(), comp.end());
      std::set<std::size_t> in_comp(comp.begin(), comp.end());
      // Walk one concrete cycle through the component, from its first node in file order.
      const std::size_t start = comp.front();
      std::vector<std::size_t> path{start};
      std::set<std::size_t> seen{start};
      std::function<bool(std::size_t)> walk = [&](std::size_t v) {
        for (std::size_t w : succ[v]) {
          if (!in_comp.count(w)) continue;
          if (w == start) return true;
          if (seen.insert(w).second) {
            path.push_back(w);
            if (walk(w)) return true;
            path.pop_back();
          }
        }
        return false;
      };
      walk(start);
      std::vector<std::string> names;
      for (std::size_t v : path) names.push_back(spec.nodes[v].name);
      names.push_back(spec.nodes[start].name);
      local.error(spec.nodes[start].mark,
                  "cycle not broken by a feedback edge: " + join_list(names, " -> ") +
                      "; mark one of its inputs `feedback: true` (with max_staleness_ms) to close the loop",
                  spec.nodes[start].name, spec.nodes[start].type);
    }
  }

  // Robots built from one pipeline file repeat the same error at the same place: keep one.
  std::set<std::pair<std::string, std::string>> seen;
  std::size_t errors = 0;
  std::string first;
  for (const auto& d : local.all()) {
    if (!seen.insert({d.mark.str(), d.message}).second && d.mark.line > 0) continue;
    if (d.severity == Diagnostic::Severity::kError) {
      diags.error(d.mark, tidy(d.message), d.node, d.plugin);
      if (errors++ == 0) first = diags.all().back().str();
    } else {
      diags.warning(d.mark, tidy(d.message), d.node, d.plugin);
    }
  }
  if (errors == 0) return OkStatus();
  return InvalidArgument((spec.file.empty() ? std::string("pipeline") : spec.file) + ": " +
                         std::to_string(errors) + (errors == 1 ? " error" : " errors") + "; first: " + first);
}

}  // namespace config_detail

Result<ValidatedPipeline> validate_pipeline(PipelineSpec spec, const PluginRegistry& registry, Diagnostics& diags) {
  // A "default" entry without a source mark in a spec from a file is one an earlier
  // validation added (the validated spec of a file given back and changed).
  bool declares_default = false;
  for (const auto& e : spec.executors)
    if (e.name == "default" && (e.mark.line > 0 || spec.file.empty())) declares_default = true;
  Status st = config_detail::validate_spec_impl(spec, registry, diags, nullptr);
  if (!st.ok()) return st;
  return ValidatedPipeline(std::move(spec), declares_default);
}

Status ValidatedPipeline::set_duration(TimeNs duration) {
  if (duration <= 0)
    return InvalidArgument("duration must be positive, got " + std::to_string(seconds(duration)) + " s");
  spec_.duration = duration;
  return OkStatus();
}

Status validate_spec(PipelineSpec& spec, const PluginRegistry& registry, Diagnostics& diags) {
  return config_detail::validate_spec_impl(spec, registry, diags, nullptr);
}

}  // namespace mcdt
