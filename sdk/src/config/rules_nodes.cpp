// Validation rules about run settings, executors, nodes and their types.
#include <algorithm>
#include <cmath>

#include "config/pipeline_reader.hpp"
#include "config/validate_rules.hpp"

namespace mcdt::config_detail {
namespace {

constexpr const char* kNoPluginLoaded =
    "No node types are registered: no plugin was loaded (check plugin_paths: in the file, --plugin-path or "
    "$MCDT_PLUGIN_PATH)";

std::string file_stem(const std::string& path) {
  auto slash = path.find_last_of('/');
  std::string f = slash == std::string::npos ? path : path.substr(slash + 1);
  auto dot = f.find('.');
  if (dot != std::string::npos) f = f.substr(0, dot);
  if (f.rfind("lib", 0) == 0) f = f.substr(3);
  return f;
}

/// Qualified names are '/'-separated identifiers: "mav1/detector", "world/bus".
bool valid_node_name(const std::string& name) {
  std::size_t start = 0;
  while (true) {
    auto slash = name.find('/', start);
    if (!is_identifier(name.substr(start, slash == std::string::npos ? std::string::npos : slash - start)))
      return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

/// A refused library whose file name resembles the type is the likely culprit.
std::string refused_note(const std::string& type, const PluginRegistry& registry) {
  std::vector<std::string> likely, others;
  for (const auto& r : registry.refusals()) {
    const std::string stem = file_stem(r.path);
    const bool match = stem.find(type) != std::string::npos || type.find(stem) != std::string::npos ||
                       (!stem.empty() && !did_you_mean(type, {stem}).empty());
    (match ? likely : others).push_back(r.path + " (" + r.reason.message() + ")");
  }
  if (!likely.empty()) return "It may come from a library that was refused: " + join_list(likely, "; ");
  if (others.empty()) return {};
  if (others.size() <= 5) return "Refused libraries that might have provided it: " + join_list(others, "; ");
  return std::to_string(others.size()) + " libraries were refused (see `mcdt plugins`)";
}

/// The node's executor, numbers and type; false when the type is missing or unknown.
bool check_node(Validation& v, NodeSpec& n, const std::vector<std::string>& executors) {
  const SourceMark& exec_mark = or_else(n.marks.executor, n.mark);
  if (!v.executors.count(n.executor))
    v.found.add(Diagnostic::error(exec_mark).for_node(n.name, n.type).saying("unknown executor '" + n.executor + "'")
                    .suggest(n.executor, executors).listing("Declared executors", executors)
                    .with_fix("declare it under `executors:`"));
  if (!std::isfinite(n.tick_hz) || n.tick_hz < 0)
    v.found.add(Diagnostic::error(n.mark).for_node(n.name, n.type).about("tick_hz").expecting("a finite number >= 0")
                    .but_got(std::to_string(n.tick_hz)));
  if (n.tick_offset < 0) v.found.error(n.mark, "tick_offset must be >= 0", n.name, n.type);
  if (n.service_time < 0) v.found.error(n.mark, "service_time must be >= 0", n.name, n.type);
  if (n.type.empty()) {
    Diagnostic d = Diagnostic::error(n.mark).for_node(n.name).saying("missing `plugin:`: which node type to run");
    const auto known = v.registry.node_types();
    if (known.empty())
      d.with_note(kNoPluginLoaded);
    else
      d.listing("Known node types", known);
    v.found.add(d);
    return false;
  }
  if (!v.registry.find(n.type)) {
    v.found.add(unknown_type(or_else(n.marks.plugin, n.mark), n.type, v.registry).for_node(n.name, n.type));
    return false;
  }
  return true;
}

}  // namespace

bool Validation::is_first(std::size_t i) const {
  auto it = index.find(spec.nodes[i].name);
  return it != index.end() && it->second == i;
}

const SourceMark& or_else(const SourceMark& mark, const SourceMark& fallback) {
  return mark.file.empty() && mark.line == 0 ? fallback : mark;
}

std::string duration_problem(TimeNs duration) {
  if (duration > 0) return {};
  return "duration must be positive, got " + std::to_string(seconds(duration)) + " s";
}

Diagnostic unknown_type(SourceMark mark, const std::string& type, const PluginRegistry& registry) {
  const auto known = registry.node_types();
  Diagnostic d = Diagnostic::error(std::move(mark)).saying("unknown node type '" + type + "'").suggest(type, known);
  std::string note = refused_note(type, registry);
  if (known.empty())
    note = kNoPluginLoaded + (note.empty() ? "" : ". " + note);
  else
    d.listing("Known node types", known);
  return d.with_note(note);
}

void check_run_settings(Validation& v) {
  PipelineSpec& spec = v.spec;
  const SourceMark file_mark{spec.file, 0, 0};
  if (spec.duration) {
    const std::string problem = duration_problem(*spec.duration);
    if (!problem.empty()) v.found.error(file_mark, problem);
  }
  for (const auto& e : spec.executors) {
    const SourceMark& at = e.mark.line ? e.mark : file_mark;
    if (!is_identifier(e.name))
      v.found.add(Diagnostic::error(at).about("executor name '" + e.name + "' is not valid")
                      .expecting("[A-Za-z_][A-Za-z0-9_]*"));
    if (!v.executors.insert(e.name).second) v.found.error(at, "duplicate executor '" + e.name + "'");
    if (e.threads < 1)
      v.found.add(Diagnostic::error(at).about("executor '" + e.name + "': threads").expecting("an integer >= 1")
                      .but_got(std::to_string(e.threads)));
  }
  if (!v.executors.count("default")) {
    spec.executors.insert(spec.executors.begin(), ExecutorSpec{"default", 1, {}});
    v.executors.insert("default");
  }
}

void check_nodes(Validation& v) {
  const std::vector<std::string> executors(v.executors.begin(), v.executors.end());
  v.types.assign(v.spec.nodes.size(), nullptr);
  for (std::size_t i = 0; i < v.spec.nodes.size(); ++i) {
    NodeSpec& n = v.spec.nodes[i];
    if (!valid_node_name(n.name))
      v.found.add(Diagnostic::error(n.mark).for_node(n.name, n.type).about("node name '" + n.name + "' is not valid")
                      .expecting("[A-Za-z_][A-Za-z0-9_]*"));
    if (auto first = v.index.find(n.name); first != v.index.end()) {
      const std::string where = v.spec.nodes[first->second].mark.str();
      v.found.add(Diagnostic::error(n.mark).for_node(n.name, n.type)
                      .saying("duplicate node name '" + n.name + "'" +
                              (where.empty() ? "" : " (first defined at " + where + ")"))
                      .with_fix("node names must be unique"));
      continue;
    }
    v.index[n.name] = i;
    v.names.push_back(n.name);
    if (check_node(v, n, executors)) v.types[i] = v.registry.find(n.type);
  }
}

}  // namespace mcdt::config_detail
