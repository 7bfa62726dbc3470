// Reading a pipeline file: run settings, executors, plugin paths and nodes.
#include "config/pipeline_reader.hpp"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <set>

namespace fs = std::filesystem;

namespace mcdt::config_detail {

const std::vector<std::string> kPipelineKeys = {"pipeline", "description", "mode",      "seed", "duration_s",
                                                "on_error", "plugin_paths", "executors", "nodes"};
const Choices<ErrorPolicy> kErrorPolicies = {{"stop", ErrorPolicy::kStop}, {"continue", ErrorPolicy::kContinue}};

namespace {

const Choices<SchedulerMode> kModes = {{"deterministic", SchedulerMode::kDeterministic},
                                       {"realtime", SchedulerMode::kRealtime}};
const std::vector<std::string> kNodeKeys = {"name", "plugin", "tick_hz", "tick_offset_ms", "executor",
                                            "service_time_ms", "on_error", "params", "inputs"};

/// The node's short name: `name:` or the forced one; "" (reported) when there is none.
std::string read_node_name(const ReadContext& c, const YAML::Node& y, const std::string& forced_name) {
  if (!forced_name.empty()) return forced_name;
  const YAML::Node n = y["name"];
  if (!n) {
    c.error(y, "node without `name:`: every node needs a unique name");
    return {};
  }
  auto name = get_string(c, n, "node name");
  if (!name) return {};
  if (!is_identifier(*name))
    c.report(c.error_at(n).about("node name '" + *name + "' is not valid").expecting(
        "[A-Za-z_][A-Za-z0-9_]* (letters, digits, underscore; no '/' or '.')"));
  return *name;
}

/// tick_hz, tick_offset_ms, service_time_ms, executor, on_error.
void read_node_settings(const ReadContext& c, const YAML::Node& y, NodeSpec& ns) {
  const About about{ns.name, ns.type};
  if (auto x = y["tick_hz"])
    if (auto v = get_number(c, x, "tick_hz", 0, true, about)) ns.tick_hz = *v;
  if (auto x = y["tick_offset_ms"])
    if (auto v = get_number(c, x, "tick_offset_ms", 0, false, about)) ns.tick_offset = from_millis(*v);
  if (auto x = y["service_time_ms"])
    if (auto v = get_number(c, x, "service_time_ms", 0, false, about)) ns.service_time = from_millis(*v);
  if (auto x = y["executor"]) {
    if (auto v = get_string(c, x, "executor", about)) ns.executor = *v;
    ns.marks.executor = c.mark(x);
  }
  if (auto x = y["on_error"])
    if (auto v = get_enum(c, x, "on_error", kErrorPolicies, about)) ns.on_error = *v;
}

void read_params(const ReadContext& c, const YAML::Node& x, NodeSpec& ns, const NodeDescriptor* d) {
  if (!x.IsMap()) {
    if (!x.IsNull())
      c.report(c.error_at(x).for_node(ns.name, ns.type).about("params").expecting("a map {name: value, ...}").but_got(
          kind_of(x)));
    return;
  }
  for (auto it = x.begin(); it != x.end(); ++it) {
    if (!it->first.IsScalar()) continue;  // a map or list cannot name a parameter
    const std::string pname = it->first.Scalar();
    if (ns.params.has(pname)) {
      c.error(it->first, "duplicate parameter '" + pname + "'", ns.name, ns.type);
      continue;
    }
    const ParamSpec* ps = d ? d->find_param(pname) : nullptr;
    ns.marks.params[pname] = ParamMark{c.mark(it->first), c.mark(it->second)};
    if (auto v = to_param(c, it->second, ps, pname, {ns.name, ns.type})) ns.params.set(pname, *v);
  }
}

void read_inputs(const ReadContext& c, const YAML::Node& x, const Scope& s, NodeSpec& ns, const NodeDescriptor* d) {
  if (!x.IsMap()) {
    if (!x.IsNull())
      c.report(c.error_at(x).for_node(ns.name, ns.type).about("inputs").expecting(
          "a map {port: <node>.<port>, ...}").but_got(kind_of(x)));
    return;
  }
  std::set<std::string> ports;
  for (auto it = x.begin(); it != x.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string port = it->first.Scalar();
    Diagnostic d_here = c.error_at(it->first).for_node(ns.name, ns.type);
    if (!ports.insert(port).second) {
      c.report(d_here.saying("duplicate input '" + port + "'").with_fix("for fan-in give a list: `" + port +
                                                                         ": [a.out, b.out]`"));
      continue;
    }
    if (d && !d->find_input(port)) {
      std::vector<std::string> names;
      for (const auto& p : d->inputs()) names.push_back(p.name);
      c.report(d_here.saying("unknown input port '" + port + "'").suggest(port, names).listing(
          "Inputs of '" + ns.type + "'", names));
      continue;
    }
    const YAML::Node v = it->second;
    if (!v.IsSequence()) {
      read_binding(c, v, port, s, ns, d);
      continue;
    }
    if (v.size() == 0)
      c.report(c.error_at(v).for_node(ns.name, ns.type).about("input '" + port + "'").saying("empty list of producers"));
    for (std::size_t k = 0; k < v.size(); ++k) read_binding(c, v[k], port, s, ns, d);
  }
}

}  // namespace

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  auto alpha = [](char ch) { return (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || ch == '_'; };
  if (!alpha(s[0])) return false;
  for (char ch : s)
    if (!alpha(ch) && !(ch >= '0' && ch <= '9')) return false;
  return true;
}

std::optional<NodeSpec> read_node(const ReadContext& c, const YAML::Node& y, const Scope& s,
                                  const std::string& forced_name) {
  if (!y.IsMap()) {
    c.report(c.error_at(y).expecting("a node (a map with name: and plugin:)").but_got(kind_of(y)));
    return std::nullopt;
  }
  NodeSpec ns;
  ns.mark = c.mark(y);
  ns.robot_id = s.robot_id;
  const std::string short_name = read_node_name(c, y, forced_name);
  if (short_name.empty()) return std::nullopt;
  ns.name = s.prefix + short_name;
  if (auto p = y["plugin"]) {
    if (auto t = get_string(c, p, "plugin", {ns.name, {}})) ns.type = *t;
    ns.marks.plugin = c.mark(p);
  }  // a missing `plugin:` is reported by validation (empty type)
  std::vector<std::string> keys = kNodeKeys;
  if (!forced_name.empty()) keys.erase(keys.begin());
  check_keys(c, y, keys, forced_name.empty() ? "node '" + short_name + "'" : "transport", {ns.name, ns.type});
  const NodeDescriptor* d = ns.type.empty() ? nullptr : c.registry->find(ns.type);
  read_node_settings(c, y, ns);
  if (auto x = y["params"]) read_params(c, x, ns, d);
  if (auto x = y["inputs"]) read_inputs(c, x, s, ns, d);
  return ns;
}

void read_nodes(const ReadContext& c, const YAML::Node& list, const Scope& s, std::vector<NodeSpec>& out) {
  if (!list.IsSequence()) {
    c.report(c.error_at(list).about("nodes").expecting("a list of nodes (`- name: ...`)").but_got(kind_of(list)));
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i)
    if (auto n = read_node(c, list[i], s)) out.push_back(std::move(*n));
}

void read_executors(const ReadContext& c, const YAML::Node& list, std::vector<ExecutorSpec>& out) {
  if (!list.IsSequence()) {
    c.report(c.error_at(list).about("executors").expecting("a list of {name: ..., threads: N}").but_got(
        kind_of(list)));
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    if (!e.IsMap()) {
      c.report(c.error_at(e).about("executor").expecting("{name: ..., threads: N}").but_got(kind_of(e)));
      continue;
    }
    check_keys(c, e, {"name", "threads"}, "executor");
    ExecutorSpec x;
    x.mark = c.mark(e);
    if (!e["name"]) {
      c.error(e, "executor without `name:`");
      continue;
    }
    if (auto t = get_string(c, e["name"], "executor name")) x.name = *t;
    if (auto t = e["threads"])
      if (auto v = get_int(c, t, "executor '" + x.name + "': threads", 1)) x.threads = static_cast<int>(*v);
    bool dup = false;
    for (const auto& o : out) dup = dup || o.name == x.name;
    if (dup) {
      c.error(e, "duplicate executor '" + x.name + "'");
      continue;
    }
    out.push_back(x);
  }
}

void read_plugin_paths(const ReadContext& c, const YAML::Node& v) {
  std::vector<YAML::Node> items;
  if (v.IsScalar()) {
    items.push_back(v);
  } else if (v.IsSequence()) {
    for (std::size_t i = 0; i < v.size(); ++i) items.push_back(v[i]);
  } else {
    c.report(c.error_at(v).about("plugin_paths").expecting("a list of directories").but_got(kind_of(v)));
    return;
  }
  for (const auto& it : items) {
    auto p = get_string(c, it, "plugin_paths");
    if (!p) continue;
    const std::string path = c.resolve(*p);
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      Status st = c.registry->load_directory(path);
      if (!st.ok()) c.error(it, "plugin path '" + *p + "': " + st.message());
    } else if (fs::is_regular_file(path, ec)) {
      (void)c.registry->load_library(path);  // refusals show up where the type is used
    } else {
      c.report(c.error_at(it).saying("plugin path '" + *p + "' (resolved to " + path + ") does not exist").with_fix(
          "paths are relative to the file that names them"));
    }
  }
}

namespace {

void read_seed(const ReadContext& c, const YAML::Node& x, PipelineSpec& spec) {
  Diagnostic d = c.error_at(x).about("seed").expecting("a non-negative integer");
  if (!x.IsScalar() || is_quoted(x) || x.Scalar().empty() || x.Scalar()[0] == '-') {
    c.report(d.but_got(x.IsScalar() ? "'" + x.Scalar() + "'" : std::string(kind_of(x))));
    return;
  }
  char* end = nullptr;
  errno = 0;
  unsigned long long v = std::strtoull(x.Scalar().c_str(), &end, 10);
  if (end != x.Scalar().c_str() + x.Scalar().size() || errno == ERANGE)
    c.report(d.but_got("'" + x.Scalar() + "'"));
  else
    spec.seed = v;
}

}  // namespace

void read_run_settings(const ReadContext& c, const YAML::Node& root, PipelineSpec& spec) {
  if (auto x = root["mode"])
    if (auto m = get_enum(c, x, "mode", kModes)) spec.mode = *m;
  if (auto x = root["seed"]) read_seed(c, x, spec);
  if (auto x = root["duration_s"])
    if (auto d = get_number(c, x, "duration_s", 0, true)) spec.duration = from_seconds(*d);
  if (auto x = root["on_error"])
    if (auto e = get_enum(c, x, "on_error", kErrorPolicies)) spec.on_error = *e;
  if (auto x = root["executors"]) read_executors(c, x, spec.executors);
}

void read_pipeline_file(const ReadContext& c, const YAML::Node& root, PipelineSpec& spec) {
  check_keys(c, root, kPipelineKeys, "pipeline file");
  if (auto x = root["plugin_paths"]) read_plugin_paths(c, x);
  if (auto n = get_string(c, root["pipeline"], "pipeline")) spec.name = *n;
  read_run_settings(c, root, spec);
  if (auto x = root["nodes"])
    read_nodes(c, x, Scope{}, spec.nodes);
  else
    c.error(root, "missing `nodes:`: a pipeline needs a list of nodes");
}

}  // namespace mcdt::config_detail
