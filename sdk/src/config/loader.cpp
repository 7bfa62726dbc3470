// YAML loading: pipeline files and fleet files into one flat PipelineSpec.
//
// Every error carries file:line:col (yaml-cpp marks are 0-based; we print 1-based), the
// node and its plugin when known, and what was expected. Loading never stops at the
// first error: the whole file is read, then validate_spec checks the graph, then the
// collected errors are returned together. See docs/yaml-format.md.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "config/validate_internal.hpp"
#include "mcdt/config.hpp"

namespace fs = std::filesystem;

namespace mcdt {
namespace {

using config_detail::is_identifier;
using config_detail::ParamMark;
using config_detail::ValidateHints;

const char* kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Null: return "nothing (null)";
    default: return "nothing";
  }
}

bool is_quoted(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "!"; }

std::optional<double> parse_double(const std::string& s) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::nan("");
  if (s == ".inf" || s == ".Inf" || s == ".INF" || s == "+.inf" || s == "+.Inf")
    return std::numeric_limits<double>::infinity();
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF") return -std::numeric_limits<double>::infinity();
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  double d = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  if (errno == ERANGE && std::isinf(d)) return d;  // 1e999: reported as not finite
  return d;
}

std::optional<std::int64_t> parse_int(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
  return static_cast<std::int64_t>(v);
}

std::optional<bool> parse_bool(const std::string& s, bool lenient) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (lenient) {
    if (s == "yes" || s == "Yes" || s == "on" || s == "On") return true;
    if (s == "no" || s == "No" || s == "off" || s == "Off") return false;
  }
  return std::nullopt;
}

/// Per-file state. `diags` may be a scratch sink for repeated expansions of one file.
struct Ctx {
  std::string file;  ///< as shown in messages
  std::string dir;   ///< relative paths resolve against it
  Diagnostics* diags;
  PluginRegistry* registry;
  ValidateHints* hints;

  SourceMark mark(const YAML::Node& n) const {
    YAML::Mark m = n.Mark();
    if (m.is_null()) return SourceMark{file, 0, 0};
    return SourceMark{file, m.line + 1, m.column + 1};
  }
  void error(const YAML::Node& at, const std::string& msg, const std::string& node = {},
             const std::string& plugin = {}) const {
    diags->error(mark(at), msg, node, plugin);
  }
  void warning(const YAML::Node& at, const std::string& msg, const std::string& node = {},
               const std::string& plugin = {}) const {
    diags->warning(mark(at), msg, node, plugin);
  }
  std::string resolve(const std::string& p) const {
    fs::path path(p);
    if (path.is_absolute() || dir.empty()) return path.lexically_normal().string();
    return (fs::path(dir) / path).lexically_normal().string();
  }
};

/// Reports unknown and duplicate keys of a map. `where` is "pipeline", "node 'x'", ...
void check_keys(const Ctx& c, const YAML::Node& map, const std::vector<std::string>& allowed,
                const std::string& where, const std::string& node = {}, const std::string& plugin = {}) {
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) {
      c.error(it->first, "expected a plain key in " + where + ", got " + kind_of(it->first), node, plugin);
      continue;
    }
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) c.error(it->first, "duplicate key '" + key + "' in " + where, node, plugin);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      c.error(it->first,
              "unknown key '" + key + "' in " + where + did_you_mean_hint(key, allowed) + ". Expected one of: " +
                  join_list(allowed),
              node, plugin);
  }
}

// --- typed scalar getters; each reports its own error and returns nullopt ---

std::optional<std::string> get_string(const Ctx& c, const YAML::Node& n, const std::string& what,
                                      const std::string& node = {}, const std::string& plugin = {}) {
  if (!n.IsScalar()) {
    c.error(n, what + ": expected a string, got " + kind_of(n), node, plugin);
    return std::nullopt;
  }
  return n.Scalar();
}

std::optional<double> get_number(const Ctx& c, const YAML::Node& n, const std::string& what, double min,
                                 bool min_exclusive, const std::string& node = {},
                                 const std::string& plugin = {}) {
  std::string bound = std::string(min_exclusive ? "> " : ">= ") + (min == 0 ? "0" : std::to_string(min));
  if (!n.IsScalar() || is_quoted(n)) {
    c.error(n, what + ": expected a number " + bound + ", got " + (n.IsScalar() ? "a string" : kind_of(n)), node,
            plugin);
    return std::nullopt;
  }
  auto d = parse_double(n.Scalar());
  if (!d) {
    c.error(n, what + ": expected a number " + bound + ", got '" + n.Scalar() + "'", node, plugin);
    return std::nullopt;
  }
  if (!std::isfinite(*d)) {
    c.error(n, what + ": expected a finite number " + bound + ", got " + n.Scalar(), node, plugin);
    return std::nullopt;
  }
  if (min_exclusive ? !(*d > min) : !(*d >= min)) {
    c.error(n, what + ": expected a number " + bound + ", got " + n.Scalar(), node, plugin);
    return std::nullopt;
  }
  return d;
}

std::optional<std::int64_t> get_int(const Ctx& c, const YAML::Node& n, const std::string& what, std::int64_t min,
                                    const std::string& node = {}, const std::string& plugin = {}) {
  const std::string expected = "expected an integer >= " + std::to_string(min);
  if (!n.IsScalar() || is_quoted(n)) {
    c.error(n, what + ": " + expected + ", got " + (n.IsScalar() ? "a string" : kind_of(n)), node, plugin);
    return std::nullopt;
  }
  auto v = parse_int(n.Scalar());
  if (!v || *v < min) {
    c.error(n, what + ": " + expected + ", got '" + n.Scalar() + "'", node, plugin);
    return std::nullopt;
  }
  return v;
}

template <class E>
std::optional<E> get_enum(const Ctx& c, const YAML::Node& n, const std::string& what,
                          const std::vector<std::pair<std::string, E>>& choices, const std::string& node = {},
                          const std::string& plugin = {}) {
  std::vector<std::string> names;
  for (const auto& [s, e] : choices) names.push_back(s);
  if (!n.IsScalar()) {
    c.error(n, what + ": expected one of " + join_list(names, " | ") + ", got " + kind_of(n), node, plugin);
    return std::nullopt;
  }
  for (const auto& [s, e] : choices)
    if (s == n.Scalar()) return e;
  c.error(n, what + ": expected one of " + join_list(names, " | ") + ", got '" + n.Scalar() + "'" +
                 did_you_mean_hint(n.Scalar(), names),
          node, plugin);
  return std::nullopt;
}

const std::vector<std::pair<std::string, ErrorPolicy>> kErrorPolicies = {{"stop", ErrorPolicy::kStop},
                                                                          {"continue", ErrorPolicy::kContinue}};
const std::vector<std::pair<std::string, SchedulerMode>> kModes = {{"deterministic", SchedulerMode::kDeterministic},
                                                                    {"realtime", SchedulerMode::kRealtime}};

// --- parameters ---

/// YAML value -> ParamValue, guided by the declared type when known. Structural errors
/// (a map, a list of maps) are reported here; types and ranges by check_param later.
std::optional<ParamValue> to_param(const Ctx& c, const YAML::Node& v, const ParamSpec* ps, const std::string& pname,
                                   const std::string& node, const std::string& plugin) {
  auto scalar_guess = [&](const YAML::Node& s) -> ParamValue {
    const std::string& t = s.Scalar();
    if (is_quoted(s)) return t;
    const ParamType want = ps ? ps->type : ParamType::kString;
    if (ps && want == ParamType::kString) return t;
    if (ps && want == ParamType::kBool) {
      if (auto b = parse_bool(t, true)) return *b;
      return t;
    }
    if (auto b = parse_bool(t, false)) return *b;
    if (auto i = parse_int(t)) return *i;
    if (auto d = parse_double(t)) return *d;
    return t;
  };
  const std::string prefix = "parameter '" + pname + "'";
  if (v.IsNull() || !v.IsDefined()) {
    c.error(v, prefix + ": no value given" + (ps ? std::string(", expected a ") + to_string(ps->type) : ""), node,
            plugin);
    return std::nullopt;
  }
  if (v.IsMap()) {
    c.error(v, prefix + ": expected " + (ps ? std::string("a ") + to_string(ps->type) : "a value") + ", got a map",
            node, plugin);
    return std::nullopt;
  }
  if (v.IsScalar()) return scalar_guess(v);
  // A sequence.
  const bool want_strings = ps ? ps->type == ParamType::kStringList : false;
  const bool want_numbers = ps ? ps->type == ParamType::kDoubleList : false;
  std::vector<double> nums;
  std::vector<std::string> strs;
  bool all_numbers = true;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const YAML::Node e = v[k];
    if (!e.IsScalar()) {
      c.error(e, prefix + ": list elements must be plain values, got " + std::string(kind_of(e)) + " at index " +
                     std::to_string(k),
              node, plugin);
      return std::nullopt;
    }
    strs.push_back(e.Scalar());
    auto d = is_quoted(e) ? std::nullopt : parse_double(e.Scalar());
    if (d)
      nums.push_back(*d);
    else
      all_numbers = false;
    if (want_numbers && !d) {
      c.error(e, prefix + ": expected a list of numbers, got '" + e.Scalar() + "' at index " + std::to_string(k),
              node, plugin);
      return std::nullopt;
    }
  }
  if (want_strings) return strs;
  if (want_numbers) return nums;
  if (ps && ps->type != ParamType::kDoubleList && ps->type != ParamType::kStringList) {
    // check_param will say "expected a number, got a list of ..."
    if (all_numbers) return nums;
    return strs;
  }
  if (all_numbers && !v.size()) return std::vector<double>{};
  if (all_numbers) return nums;
  return strs;
}

// --- node parsing ---

/// Scope of names: "" (plain pipeline), "mav1/" (a robot), "world/" (the world).
struct Scope {
  std::string prefix;
  std::uint32_t robot_id = 0;
  bool world = false;
  const std::vector<std::string>* robot_names = nullptr;  ///< for "*/node.port" in the world
};

const std::vector<std::string> kNodeKeys = {"name", "plugin", "tick_hz", "tick_offset_ms", "executor",
                                            "service_time_ms", "on_error", "params", "inputs"};
const std::vector<std::string> kBindingKeys = {"from", "external", "policy", "size", "overflow", "tolerance_ms",
                                               "feedback", "max_staleness_ms", "accept"};

/// Resolves "node.port" in a scope into (qualified nodes, port).
bool resolve_from(const Ctx& c, const YAML::Node& at, const std::string& text, const Scope& s,
                  std::vector<std::string>& nodes, std::string& port, const std::string& node,
                  const std::string& plugin) {
  auto dot = text.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
    c.error(at, "expected '<node>.<port>' (e.g. 'camera.frame'), got '" + text + "'", node, plugin);
    return false;
  }
  std::string n = text.substr(0, dot);
  port = text.substr(dot + 1);
  if (n.rfind("*/", 0) == 0) {
    if (!s.world || !s.robot_names) {
      c.error(at, "'" + text + "': the '*/' wildcard (fan-in from every robot) is only allowed in the world's nodes",
              node, plugin);
      return false;
    }
    for (const auto& r : *s.robot_names) nodes.push_back(r + "/" + n.substr(2));
    if (s.robot_names->empty()) c.warning(at, "'" + text + "': the fleet has no robots", node, plugin);
    return true;
  }
  if (n.find('/') != std::string::npos)
    nodes.push_back(n);  // already qualified: "world/bus", "mav2/detector"
  else
    nodes.push_back(s.prefix + n);
  return true;
}

void parse_binding(const Ctx& c, const YAML::Node& v, const std::string& port, const Scope& s, NodeSpec& ns,
                   const NodeDescriptor* d, bool* explicit_policy_seen) {
  InputBinding b;
  b.port = port;
  b.mark = c.mark(v);
  std::vector<std::pair<std::string, std::string>> from_ports;  // (qualified node, port)
  bool policy_given = false;
  const std::string& nn = ns.name;
  const std::string& pl = ns.type;
  const std::string what = "input '" + port + "'";
  if (v.IsScalar()) {
    std::vector<std::string> these;
    std::string port_of_this;
    if (!resolve_from(c, v, v.Scalar(), s, these, port_of_this, nn, pl)) return;
    for (const auto& f : these) from_ports.push_back({f, port_of_this});
  } else if (v.IsMap()) {
    check_keys(c, v, kBindingKeys, what + " of node '" + nn + "'", nn, pl);
    if (auto x = v["external"]) {
      if (!x.IsScalar() || !parse_bool(x.Scalar(), true))
        c.error(x, what + ": external: expected true or false", nn, pl);
      else
        b.external = *parse_bool(x.Scalar(), true);
    }
    if (auto x = v["from"]) {
      // One producer, or a list of them (fan-in sharing this binding's policy).
      std::vector<YAML::Node> items;
      if (x.IsSequence()) {
        if (x.size() == 0) c.error(x, what + ": from: empty list of producers", nn, pl);
        for (std::size_t k = 0; k < x.size(); ++k) items.push_back(x[k]);
      } else {
        items.push_back(x);
      }
      for (const auto& item : items) {
        auto t = get_string(c, item, what + ": from", nn, pl);
        if (!t) return;
        std::vector<std::string> these;
        std::string port_of_this;
        if (!resolve_from(c, item, *t, s, these, port_of_this, nn, pl)) return;
        for (const auto& f : these) from_ports.push_back({f, port_of_this});
      }
    } else if (!b.external) {
      c.error(v, what + ": expected `from: <node>.<port>` or `external: true`", nn, pl);
      return;
    }
    if (b.external && v["from"]) {
      c.error(v["from"], what + ": an external input cannot also have `from`", nn, pl);
      return;
    }
    if (auto x = v["feedback"]) {
      if (!x.IsScalar() || !parse_bool(x.Scalar(), true))
        c.error(x, what + ": feedback: expected true or false", nn, pl);
      else
        b.feedback = *parse_bool(x.Scalar(), true);
    }
    if (auto x = v["policy"]) {
      if (auto p = get_enum<InputPolicy>(c, x, what + ": policy",
                                         {{"trigger", InputPolicy::kTrigger},
                                          {"latest", InputPolicy::kLatest},
                                          {"queue", InputPolicy::kQueue},
                                          {"sync", InputPolicy::kSync}},
                                         nn, pl)) {
        b.policy = *p;
        policy_given = true;
        if (b.feedback && *p != InputPolicy::kLatest && *p != InputPolicy::kQueue)
          c.error(x, what + ": a feedback edge is latest (never triggers) or queue (every packet triggers, none "
                     "is lost); got " + x.Scalar(), nn, pl);
      }
    }
    if (auto x = v["size"]) {
      if (b.policy != InputPolicy::kQueue)
        c.error(x, what + ": 'size' only applies to `policy: queue`", nn, pl);
      else if (auto n = get_int(c, x, what + ": size", 1, nn, pl))
        b.queue_size = static_cast<std::size_t>(*n);
    }
    if (auto x = v["overflow"]) {
      if (b.policy != InputPolicy::kQueue)
        c.error(x, what + ": 'overflow' only applies to `policy: queue`", nn, pl);
      else if (auto o = get_enum<OverflowAction>(c, x, what + ": overflow",
                                                 {{"drop_oldest", OverflowAction::kDropOldest},
                                                  {"block", OverflowAction::kBlock}},
                                                 nn, pl))
        b.overflow = *o;
    }
    if (auto x = v["tolerance_ms"]) {
      if (b.policy != InputPolicy::kSync)
        c.error(x, what + ": 'tolerance_ms' only applies to `policy: sync`", nn, pl);
      else if (auto t = get_number(c, x, what + ": tolerance_ms", 0, false, nn, pl))
        b.sync_tolerance = from_millis(*t);
    }
    if (auto x = v["max_staleness_ms"]) {
      if (auto t = get_number(c, x, what + ": max_staleness_ms", 0, false, nn, pl)) b.max_staleness = from_millis(*t);
    }
    if (auto x = v["accept"]) {
      if (auto a = get_enum<RobotFilter>(c, x, what + ": accept",
                                         {{"all", RobotFilter::kAll}, {"own", RobotFilter::kOwn},
                                          {"others", RobotFilter::kOthers}},
                                         nn, pl))
        b.accept = *a;
    }
  } else {
    c.error(v, what + ": expected '<node>.<port>', a list of them, or a map {from: ..., policy: ...}; got " +
                   kind_of(v),
            nn, pl);
    return;
  }
  if (!policy_given) {
    // Default: the node type's first declared input triggers, the others are latest.
    const bool first = d && !d->inputs().empty() && d->inputs().front().name == port;
    b.policy = (first && !b.feedback) ? InputPolicy::kTrigger : InputPolicy::kLatest;
  }
  (void)explicit_policy_seen;
  if (b.external) {
    ns.inputs.push_back(b);
    return;
  }
  for (const auto& [node, port_name] : from_ports) {
    InputBinding copy = b;
    copy.from_node = node;
    copy.from_port = port_name;
    ns.inputs.push_back(copy);
  }
}

/// Parses one node map. `forced_name` names the transport shorthand.
std::optional<NodeSpec> parse_node(const Ctx& c, const YAML::Node& y, const Scope& s,
                                   const std::string& forced_name = {}) {
  if (!y.IsMap()) {
    c.error(y, "expected a node (a map with name: and plugin:), got " + std::string(kind_of(y)));
    return std::nullopt;
  }
  NodeSpec ns;
  ns.mark = c.mark(y);
  ns.robot_id = s.robot_id;
  std::string short_name = forced_name;
  if (forced_name.empty()) {
    if (auto n = y["name"]) {
      if (auto t = get_string(c, n, "node name")) {
        short_name = *t;
        if (!is_identifier(short_name)) {
          c.error(n, "node name '" + short_name + "' is not valid: expected [A-Za-z_][A-Za-z0-9_]* (letters, digits, "
                                                   "underscore; no '/' or '.')");
        }
      }
    } else {
      c.error(y, "node without `name:`: every node needs a unique name");
    }
  }
  if (short_name.empty()) return std::nullopt;
  ns.name = s.prefix + short_name;

  if (auto p = y["plugin"]) {
    if (auto t = get_string(c, p, "plugin", ns.name)) ns.type = *t;
    c.hints->type_marks[ns.name] = c.mark(p);
  }  // a missing `plugin:` is reported by validate_spec (empty type)
  const std::string where = forced_name.empty() ? "node '" + short_name + "'" : "transport";
  std::vector<std::string> keys = kNodeKeys;
  if (!forced_name.empty()) keys.erase(keys.begin());
  check_keys(c, y, keys, where, ns.name, ns.type);
  const NodeDescriptor* d = ns.type.empty() ? nullptr : c.registry->find(ns.type);

  if (auto x = y["tick_hz"])
    if (auto v = get_number(c, x, "tick_hz", 0, true, ns.name, ns.type)) ns.tick_hz = *v;
  if (auto x = y["tick_offset_ms"])
    if (auto v = get_number(c, x, "tick_offset_ms", 0, false, ns.name, ns.type)) ns.tick_offset = from_millis(*v);
  if (auto x = y["service_time_ms"])
    if (auto v = get_number(c, x, "service_time_ms", 0, false, ns.name, ns.type)) ns.service_time = from_millis(*v);
  if (auto x = y["executor"]) {
    if (auto v = get_string(c, x, "executor", ns.name, ns.type)) ns.executor = *v;
    c.hints->executor_marks[ns.name] = c.mark(x);
  }
  if (auto x = y["on_error"])
    if (auto v = get_enum(c, x, "on_error", kErrorPolicies, ns.name, ns.type)) ns.on_error = *v;

  if (auto x = y["params"]) {
    if (x.IsMap()) {
      for (auto it = x.begin(); it != x.end(); ++it) {
        if (!it->first.IsScalar()) continue;
        const std::string pname = it->first.Scalar();
        if (ns.params.has(pname)) {
          c.error(it->first, "duplicate parameter '" + pname + "'", ns.name, ns.type);
          continue;
        }
        const ParamSpec* ps = d ? d->find_param(pname) : nullptr;
        c.hints->param_marks[ns.name][pname] = ParamMark{c.mark(it->first), c.mark(it->second)};
        if (auto v = to_param(c, it->second, ps, pname, ns.name, ns.type)) ns.params.set(pname, *v);
      }
    } else if (!x.IsNull()) {
      c.error(x, "params: expected a map {name: value, ...}, got " + std::string(kind_of(x)), ns.name, ns.type);
    }
  }

  if (auto x = y["inputs"]) {
    if (x.IsMap()) {
      std::set<std::string> ports;
      for (auto it = x.begin(); it != x.end(); ++it) {
        if (!it->first.IsScalar()) continue;
        const std::string port = it->first.Scalar();
        if (!ports.insert(port).second) {
          c.error(it->first, "duplicate input '" + port + "'; for fan-in give a list: `" + port + ": [a.out, b.out]`",
                  ns.name, ns.type);
          continue;
        }
        if (d && !d->find_input(port)) {
          std::vector<std::string> names;
          for (const auto& p : d->inputs()) names.push_back(p.name);
          c.error(it->first,
                  "unknown input port '" + port + "'" + did_you_mean_hint(port, names) + ". Inputs of '" + ns.type +
                      "': " + (names.empty() ? std::string("none") : join_list(names)),
                  ns.name, ns.type);
          continue;
        }
        const YAML::Node v = it->second;
        if (v.IsSequence()) {
          if (v.size() == 0) c.error(v, "input '" + port + "': empty list of producers", ns.name, ns.type);
          for (std::size_t k = 0; k < v.size(); ++k) parse_binding(c, v[k], port, s, ns, d, nullptr);
        } else {
          parse_binding(c, v, port, s, ns, d, nullptr);
        }
      }
    } else if (!x.IsNull()) {
      c.error(x, "inputs: expected a map {port: <node>.<port>, ...}, got " + std::string(kind_of(x)), ns.name, ns.type);
    }
  }
  return ns;
}

void parse_nodes(const Ctx& c, const YAML::Node& list, const Scope& s, std::vector<NodeSpec>& out) {
  if (!list.IsSequence()) {
    c.error(list, "nodes: expected a list of nodes (`- name: ...`), got " + std::string(kind_of(list)));
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i)
    if (auto n = parse_node(c, list[i], s)) out.push_back(std::move(*n));
}

void parse_executors(const Ctx& c, const YAML::Node& list, std::vector<ExecutorSpec>& out) {
  if (!list.IsSequence()) {
    c.error(list, "executors: expected a list of {name: ..., threads: N}, got " + std::string(kind_of(list)));
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    if (!e.IsMap()) {
      c.error(e, "executor: expected {name: ..., threads: N}, got " + std::string(kind_of(e)));
      continue;
    }
    check_keys(c, e, {"name", "threads"}, "executor");
    ExecutorSpec x;
    x.mark = c.mark(e);
    if (auto n = e["name"]) {
      if (auto t = get_string(c, n, "executor name")) x.name = *t;
    } else {
      c.error(e, "executor without `name:`");
      continue;
    }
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

void load_plugin_paths(const Ctx& c, const YAML::Node& v) {
  std::vector<YAML::Node> items;
  if (v.IsScalar()) {
    items.push_back(v);
  } else if (v.IsSequence()) {
    for (std::size_t i = 0; i < v.size(); ++i) items.push_back(v[i]);
  } else {
    c.error(v, "plugin_paths: expected a list of directories, got " + std::string(kind_of(v)));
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
      c.error(it, "plugin path '" + *p + "' (resolved to " + path +
                      ") does not exist; paths are relative to the file that names them");
    }
  }
}

/// Reads and parses a YAML file or string; reports syntax errors with file:line:col.
std::optional<YAML::Node> parse_yaml(const std::string& text, const std::string& file, Diagnostics& diags) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    SourceMark m{file, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1};
    diags.error(m, "YAML syntax error: " + e.msg);
    return std::nullopt;
  }
}

std::optional<std::string> read_file(const std::string& path, Diagnostics& diags, SourceMark where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (where.file.empty()) where.file = path;
    diags.error(where, "cannot open '" + path + "': " + std::strerror(errno));
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::vector<std::string> kPipelineKeys = {"pipeline", "description", "mode",     "seed",     "duration_s",
                                                "on_error", "plugin_paths", "executors", "nodes"};
const std::vector<std::string> kFleetKeys = {"fleet",     "description", "mode",  "seed",      "duration_s", "on_error",
                                             "plugin_paths", "executors", "world", "transport", "robots"};

/// Top-level run settings shared by pipeline and fleet files.
void parse_run_settings(const Ctx& c, const YAML::Node& root, PipelineSpec& spec) {
  if (auto x = root["mode"])
    if (auto m = get_enum(c, x, "mode", kModes)) spec.mode = *m;
  if (auto x = root["seed"]) {
    if (!x.IsScalar() || is_quoted(x) || x.Scalar().empty() || x.Scalar()[0] == '-') {
      c.error(x, "seed: expected a non-negative integer, got " +
                     (x.IsScalar() ? "'" + x.Scalar() + "'" : std::string(kind_of(x))));
    } else {
      char* end = nullptr;
      errno = 0;
      unsigned long long v = std::strtoull(x.Scalar().c_str(), &end, 10);
      if (end != x.Scalar().c_str() + x.Scalar().size() || errno == ERANGE)
        c.error(x, "seed: expected a non-negative integer, got '" + x.Scalar() + "'");
      else
        spec.seed = v;
    }
  }
  if (auto x = root["duration_s"])
    if (auto d = get_number(c, x, "duration_s", 0, true)) spec.duration = from_seconds(*d);
  if (auto x = root["on_error"])
    if (auto e = get_enum(c, x, "on_error", kErrorPolicies)) spec.on_error = *e;
  if (auto x = root["executors"]) parse_executors(c, x, spec.executors);
}

struct LoadState {
  PluginRegistry& registry;
  Diagnostics& diags;  ///< this load's diagnostics
  ValidateHints hints;
};

void load_pipeline(LoadState& st, const YAML::Node& root, const std::string& file, const std::string& dir,
                   PipelineSpec& spec) {
  Ctx c{file, dir, &st.diags, &st.registry, &st.hints};
  check_keys(c, root, kPipelineKeys, "pipeline file");
  if (auto x = root["plugin_paths"]) load_plugin_paths(c, x);
  if (auto n = get_string(c, root["pipeline"], "pipeline")) spec.name = *n;
  parse_run_settings(c, root, spec);
  if (auto x = root["nodes"])
    parse_nodes(c, x, Scope{}, spec.nodes);
  else
    c.error(root, "missing `nodes:`: a pipeline needs a list of nodes");
}

struct RobotFile {
  std::string path;
  std::string shown;  ///< as printed in messages
  std::optional<YAML::Node> root;
  bool expanded_once = false;
};

void load_fleet(LoadState& st, const YAML::Node& root, const std::string& file, const std::string& dir,
                PipelineSpec& spec) {
  Ctx c{file, dir, &st.diags, &st.registry, &st.hints};
  check_keys(c, root, kFleetKeys, "fleet file");
  if (auto x = root["plugin_paths"]) load_plugin_paths(c, x);
  if (auto n = get_string(c, root["fleet"], "fleet")) spec.name = *n;
  parse_run_settings(c, root, spec);

  // Robots first: their names qualify nodes and feed "*/node.port" in the world.
  struct Robot {
    std::string name;
    std::uint32_t id = 0;
    std::string file;  // resolved
    YAML::Node y;
  };
  std::vector<Robot> robots;
  std::vector<std::string> robot_names;
  std::map<std::string, RobotFile> files;
  if (auto rs = root["robots"]) {
    if (!rs.IsSequence()) {
      c.error(rs, "robots: expected a list of {name, id, pipeline, overrides}, got " + std::string(kind_of(rs)));
    } else {
      std::map<std::string, SourceMark> names;
      std::map<std::int64_t, std::string> ids;
      for (std::size_t i = 0; i < rs.size(); ++i) {
        const YAML::Node r = rs[i];
        if (!r.IsMap()) {
          c.error(r, "robot: expected {name, id, pipeline, overrides}, got " + std::string(kind_of(r)));
          continue;
        }
        check_keys(c, r, {"name", "id", "pipeline", "overrides"}, "robot");
        Robot rb;
        rb.y = r;
        bool ok = true;
        if (auto n = r["name"]) {
          if (auto t = get_string(c, n, "robot name")) {
            rb.name = *t;
            if (!is_identifier(rb.name) || rb.name == "world") {
              c.error(n, "robot name '" + rb.name + "' is not valid: expected [A-Za-z_][A-Za-z0-9_]*, not 'world'");
              ok = false;
            } else if (names.count(rb.name)) {
              c.error(n, "duplicate robot name '" + rb.name + "' (first at " + names[rb.name].str() + ")");
              ok = false;
            } else {
              names[rb.name] = c.mark(n);
            }
          } else {
            ok = false;
          }
        } else {
          c.error(r, "robot without `name:`");
          ok = false;
        }
        if (auto x = r["id"]) {
          if (auto v = get_int(c, x, "robot id", 1)) {
            if (*v > 0xFFFFFFFFLL) {
              c.error(x, "robot id: expected an integer in [1, 4294967295], got " + x.Scalar());
            } else if (ids.count(*v)) {
              c.error(x, "duplicate robot id " + std::to_string(*v) + " (already used by robot '" + ids[*v] +
                             "'); robot ids must be unique");
            } else {
              ids[*v] = rb.name;
              rb.id = static_cast<std::uint32_t>(*v);
            }
          }
        } else {
          c.error(r, "robot '" + rb.name + "' without `id:` (an integer >= 1, unique in the fleet)");
        }
        if (auto p = r["pipeline"]) {
          if (auto t = get_string(c, p, "robot pipeline")) {
            rb.file = c.resolve(*t);
            auto& rf = files[rb.file];
            if (rf.path.empty()) {
              rf.path = rb.file;
              rf.shown = rb.file;
              std::error_code ec;
              auto rel = fs::relative(rb.file, fs::current_path(ec), ec);
              if (!ec && !rel.empty() && rel.string().rfind("..", 0) != 0) rf.shown = rel.string();
              if (auto text = read_file(rb.file, st.diags, c.mark(p))) {
                if (auto y = parse_yaml(*text, rf.shown, st.diags)) {
                  if (!y->IsMap() || !(*y)["pipeline"]) {
                    st.diags.error(SourceMark{rf.shown, 1, 1},
                                   "robot pipeline file: expected a top-level `pipeline:` key");
                  } else {
                    rf.root = *y;
                    Ctx rc{rf.shown, fs::path(rb.file).parent_path().string(), &st.diags, &st.registry, &st.hints};
                    if (auto pp = (*y)["plugin_paths"]) load_plugin_paths(rc, pp);
                  }
                }
              }
            }
          } else {
            ok = false;
          }
        } else {
          c.error(r, "robot '" + rb.name + "' without `pipeline:` (a pipeline file, relative to this fleet file)");
        }
        if (ok) {
          robots.push_back(rb);
          robot_names.push_back(rb.name);
        }
      }
    }
  } else {
    c.error(root, "missing `robots:`: a fleet needs a list of robots");
  }

  // The world: shared nodes, qualified world/<name>.
  Scope world{"world/", 0, true, &robot_names};
  if (auto w = root["world"]) {
    if (!w.IsMap()) {
      c.error(w, "world: expected a map with `nodes:`, got " + std::string(kind_of(w)));
    } else {
      check_keys(c, w, {"nodes"}, "world");
      if (auto n = w["nodes"]) parse_nodes(c, n, world, spec.nodes);
    }
  }
  if (auto t = root["transport"])
    if (auto n = parse_node(c, t, world, "transport")) spec.nodes.push_back(std::move(*n));

  // Each robot: its pipeline's nodes, qualified <robot>/<name>, with its overrides.
  for (const auto& rb : robots) {
    auto fit = files.find(rb.file);
    if (fit == files.end() || !fit->second.root) continue;
    RobotFile& rf = fit->second;
    // A file shared by several robots reports its own (syntax-level) errors once.
    Diagnostics scratch;
    Ctx rc{rf.shown, fs::path(rb.file).parent_path().string(), rf.expanded_once ? &scratch : &st.diags,
           &st.registry, &st.hints};
    const YAML::Node& y = *rf.root;
    if (!rf.expanded_once) {
      check_keys(rc, y, kPipelineKeys, "pipeline file");
      if (auto x = y["executors"]) {
        std::vector<ExecutorSpec> ex;
        parse_executors(rc, x, ex);
        for (auto& e : ex) {
          auto it = std::find_if(spec.executors.begin(), spec.executors.end(),
                                 [&](const ExecutorSpec& o) { return o.name == e.name; });
          if (it == spec.executors.end())
            spec.executors.push_back(e);
          else if (it->threads != e.threads)
            st.diags.warning(e.mark, "executor '" + e.name + "' is also declared at " + it->mark.str() +
                                         " with " + std::to_string(it->threads) + " threads; that one is used");
        }
      }
    }
    std::optional<ErrorPolicy> robot_on_error;
    if (auto x = y["on_error"]) robot_on_error = get_enum(rc, x, "on_error", kErrorPolicies);
    rf.expanded_once = true;
    std::vector<NodeSpec> nodes;
    Scope s{rb.name + "/", rb.id, false, nullptr};
    if (auto x = y["nodes"])
      parse_nodes(rc, x, s, nodes);
    else
      rc.error(y, "missing `nodes:`: a pipeline needs a list of nodes");
    for (auto& n : nodes)
      if (!n.on_error && robot_on_error) n.on_error = robot_on_error;

    // overrides: "<node>.<param>": value
    if (auto ov = rb.y["overrides"]) {
      if (!ov.IsMap()) {
        c.error(ov, "overrides: expected a map {\"<node>.<param>\": value}, got " + std::string(kind_of(ov)));
      } else {
        std::vector<std::string> short_names;
        for (const auto& n : nodes) short_names.push_back(n.name.substr(s.prefix.size()));
        for (auto it = ov.begin(); it != ov.end(); ++it) {
          if (!it->first.IsScalar()) continue;
          const std::string key = it->first.Scalar();
          auto dot = key.find('.');
          if (dot == std::string::npos || dot == 0 || dot + 1 == key.size()) {
            c.error(it->first, "override '" + key + "' of robot '" + rb.name + "': expected \"<node>.<param>\"");
            continue;
          }
          const std::string node = key.substr(0, dot), param = key.substr(dot + 1);
          auto nit = std::find_if(nodes.begin(), nodes.end(),
                                  [&](const NodeSpec& n) { return n.name == s.prefix + node; });
          if (nit == nodes.end()) {
            c.error(it->first, "override '" + key + "' of robot '" + rb.name + "': unknown node '" + node + "' in " +
                                   rf.shown + did_you_mean_hint(node, short_names) + ". Its nodes: " + join_list(short_names));
            continue;
          }
          const NodeDescriptor* d = st.registry.find(nit->type);
          const ParamSpec* ps = d ? d->find_param(param) : nullptr;
          if (d && !ps) {
            std::vector<std::string> declared;
            for (const auto& p : d->params()) declared.push_back(p.name);
            c.error(it->first,
                    "override '" + key + "' of robot '" + rb.name + "': node '" + node + "' (" + nit->type +
                        ") has no parameter '" + param + "'" + did_you_mean_hint(param, declared) +
                        (declared.empty() ? "" : ". Its parameters: " + join_list(declared)),
                    nit->name, nit->type);
            continue;
          }
          if (auto v = to_param(c, it->second, ps, param, nit->name, nit->type)) {
            nit->params.set(param, *v);
            st.hints.param_marks[nit->name][param] = ParamMark{c.mark(it->first), c.mark(it->second)};
          }
        }
      }
    }
    for (auto& n : nodes) spec.nodes.push_back(std::move(n));
  }
}

/// Copies `from` into `to` with tidied messages; counts errors and keeps the first.
void append_tidy(const Diagnostics& from, Diagnostics& to, std::size_t& errors, std::string& first) {
  for (const auto& d : from.all()) {
    if (d.severity == Diagnostic::Severity::kError) {
      to.error(d.mark, config_detail::tidy(d.message), d.node, d.plugin);
      if (errors++ == 0) first = to.all().back().str();
    } else {
      to.warning(d.mark, config_detail::tidy(d.message), d.node, d.plugin);
    }
  }
}

Result<PipelineSpec> load_text(const std::string& text, const std::string& file, const std::string& dir,
                               PluginRegistry& registry, Diagnostics& diags) {
  Diagnostics mine;
  LoadState st{registry, mine, {}};
  PipelineSpec spec;
  spec.file = file;
  auto root = parse_yaml(text, file, mine);
  if (root) {
    if (!root->IsMap()) {
      mine.error(SourceMark{file, 1, 1}, std::string("expected a map with a top-level `pipeline:` or `fleet:` key, got ") +
                                             kind_of(*root));
    } else if ((*root)["fleet"]) {
      load_fleet(st, *root, file, dir, spec);
    } else if ((*root)["pipeline"]) {
      load_pipeline(st, *root, file, dir, spec);
    } else {
      mine.error(SourceMark{file, 1, 1},
                 "expected a top-level `pipeline: <name>` (one pipeline) or `fleet: <name>` (robots + world) key");
    }
    if (root->IsMap() && ((*root)["fleet"] || (*root)["pipeline"]))
      (void)config_detail::validate_spec_impl(spec, registry, mine, &st.hints);
  }
  std::size_t errors = 0;
  std::string first;
  append_tidy(mine, diags, errors, first);
  if (errors)
    return InvalidArgument(file + ": " + std::to_string(errors) + (errors == 1 ? " error" : " errors") +
                           " (nothing was run); first: " + first);
  return spec;
}

}  // namespace

Result<PipelineSpec> load_config_file(const std::string& path, PluginRegistry& registry, Diagnostics& diags) {
  auto text = read_file(path, diags, SourceMark{path, 0, 0});
  if (!text) return NotFound("cannot open config file '" + path + "'");
  std::string dir = fs::path(path).parent_path().string();
  return load_text(*text, path, dir, registry, diags);
}

Result<PipelineSpec> load_config_string(const std::string& yaml, const std::string& name, PluginRegistry& registry,
                                        Diagnostics& diags) {
  return load_text(yaml, name, std::string(), registry, diags);
}

Status apply_overlay_file(PipelineSpec& spec, const std::string& overlay_path, const PluginRegistry& registry,
                          Diagnostics& diags) {
  Diagnostics mine;
  auto finish = [&]() -> Status {
    std::size_t errors = 0;
    std::string first;
    append_tidy(mine, diags, errors, first);
    if (!errors) return OkStatus();
    return InvalidArgument(overlay_path + ": " + std::to_string(errors) + (errors == 1 ? " error" : " errors") +
                           " in the overlay; first: " + first);
  };
  auto text = read_file(overlay_path, mine, SourceMark{overlay_path, 0, 0});
  if (!text) return finish();
  auto root = parse_yaml(*text, overlay_path, mine);
  if (!root) return finish();
  ValidateHints hints;
  // The registry is only read here; Ctx wants a mutable one for plugin_paths, never used.
  Ctx c{overlay_path, fs::path(overlay_path).parent_path().string(), &mine, const_cast<PluginRegistry*>(&registry),
        &hints};
  if (!root->IsMap() || !(*root)["overlay"]) {
    mine.error(SourceMark{overlay_path, 1, 1}, "expected a top-level `overlay: <name>` key");
    return finish();
  }
  check_keys(c, *root, {"overlay", "description", "overrides"}, "overlay file");
  const YAML::Node ov = (*root)["overrides"];
  if (!ov) return finish();
  if (!ov.IsMap()) {
    c.error(ov, "overrides: expected a map {\"<node>.<param>\": value, \"<node>.plugin\": type}, got " +
                    std::string(kind_of(ov)));
    return finish();
  }
  std::vector<std::string> all_names;
  for (const auto& n : spec.nodes) all_names.push_back(n.name);
  // Nodes a key names: "mav1/rx" exactly, or "*/rx" = every robot's rx.
  auto targets = [&](const std::string& pattern) {
    std::vector<NodeSpec*> out;
    for (auto& n : spec.nodes) {
      if (pattern.rfind("*/", 0) == 0) {
        auto slash = n.name.find('/');
        if (slash != std::string::npos && n.name.compare(0, slash, "world") != 0 &&
            n.name.substr(slash + 1) == pattern.substr(2))
          out.push_back(&n);
      } else if (n.name == pattern) {
        out.push_back(&n);
      }
    }
    return out;
  };
  struct Item {
    YAML::Node key, value;
    std::string node, what;
  };
  std::vector<Item> type_changes, param_sets;
  for (auto it = ov.begin(); it != ov.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string key = it->first.Scalar();
    auto dot = key.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == key.size()) {
      c.error(it->first, "override '" + key + "': expected \"<node>.<param>\" or \"<node>.plugin\"");
      continue;
    }
    Item item{it->first, it->second, key.substr(0, dot), key.substr(dot + 1)};
    (item.what == "plugin" ? type_changes : param_sets).push_back(item);
  }
  // Type changes first, so "x.plugin" and "x.param" work in any order.
  for (auto& item : type_changes) {
    auto nodes = targets(item.node);
    if (nodes.empty()) {
      c.error(item.key, "override '" + item.key.Scalar() + "': no node '" + item.node + "' in " + spec.file +
                            did_you_mean_hint(item.node, all_names));
      continue;
    }
    auto t = get_string(c, item.value, "override '" + item.key.Scalar() + "'");
    if (!t) continue;
    if (!registry.find(*t)) {
      c.error(item.value, config_detail::unknown_type_message(*t, registry));
      continue;
    }
    for (NodeSpec* n : nodes) {
      n->type = *t;
      n->params = Params();  // the new type's defaults
    }
  }
  for (auto& item : param_sets) {
    auto nodes = targets(item.node);
    if (nodes.empty()) {
      c.error(item.key, "override '" + item.key.Scalar() + "': no node '" + item.node + "' in " + spec.file +
                            did_you_mean_hint(item.node, all_names));
      continue;
    }
    for (NodeSpec* n : nodes) {
      const NodeDescriptor* d = registry.find(n->type);
      const ParamSpec* ps = d ? d->find_param(item.what) : nullptr;
      if (d && !ps) {
        std::vector<std::string> declared;
        for (const auto& p : d->params()) declared.push_back(p.name);
        c.error(item.key,
                "override '" + item.key.Scalar() + "': node '" + n->name + "' (" + n->type +
                    ") has no parameter '" + item.what + "'" + did_you_mean_hint(item.what, declared) +
                    (declared.empty() ? "" : ". Its parameters: " + join_list(declared)),
                n->name, n->type);
        break;
      }
      auto v = to_param(c, item.value, ps, item.what, n->name, n->type);
      if (!v) break;
      if (ps) {
        auto checked = check_param(*ps, *v);
        if (auto* e = std::get_if<std::string>(&checked)) {
          c.error(item.value, "parameter '" + item.what + "' " + *e, n->name, n->type);
          break;
        }
        n->params.set(item.what, std::get<ParamValue>(checked));
      } else {
        n->params.set(item.what, *v);
      }
    }
  }
  if (!mine.has_errors()) (void)validate_spec(spec, registry, mine);
  return finish();
}

}  // namespace mcdt
