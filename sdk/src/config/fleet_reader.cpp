// Reading a fleet file: the robots (each a pipeline file, expanded with qualified names
// "mav1/detector" and its overrides applied), the world's shared nodes and the transport.
#include <algorithm>
#include <filesystem>
#include <map>

#include "config/overrides.hpp"
#include "config/pipeline_reader.hpp"

namespace fs = std::filesystem;

namespace mcdt::config_detail {
namespace {

const std::vector<std::string> kFleetKeys = {"fleet",        "description", "mode",  "seed",      "duration_s",
                                             "on_error",     "plugin_paths", "executors", "world", "transport",
                                             "robots"};

struct Robot {
  std::string name;
  std::uint32_t id = 0;
  std::string file;  ///< resolved path of its pipeline file
  YAML::Node y;
};

/// A robot pipeline file, read once however many robots use it.
struct RobotFile {
  std::string shown;  ///< as printed in messages
  std::optional<YAML::Node> root;
  bool expanded_once = false;
};

struct Fleet {
  std::vector<Robot> robots;
  std::vector<std::string> robot_names;
  std::map<std::string, RobotFile> files;  ///< by resolved path
  std::map<std::string, SourceMark> name_marks;
  std::map<std::int64_t, std::string> ids;
};

/// The path as shown in messages: relative to the working directory when below it.
std::string shown_path(const std::string& path) {
  std::error_code ec;
  auto rel = fs::relative(path, fs::current_path(ec), ec);
  if (!ec && !rel.empty() && rel.string().rfind("..", 0) != 0) return rel.string();
  return path;
}

ReadContext robot_context(const ReadContext& c, const RobotFile& rf, const std::string& path, Diagnostics* sink) {
  return ReadContext{rf.shown, fs::path(path).parent_path().string(), sink, c.registry};
}

void read_robot_file(const ReadContext& c, const YAML::Node& at, const std::string& path, Fleet& f) {
  if (f.files.count(path)) return;
  RobotFile& rf = f.files[path];
  rf.shown = shown_path(path);
  auto text = read_text_file(path, *c.diags, c.mark(at));
  if (!text) return;
  auto y = parse_yaml(*text, rf.shown, *c.diags);
  if (!y) return;
  if (!y->IsMap() || !(*y)["pipeline"]) {
    c.diags->error(SourceMark{rf.shown, 1, 1}, "robot pipeline file: expected a top-level `pipeline:` key");
    return;
  }
  rf.root = *y;
  if (auto pp = (*y)["plugin_paths"]) read_plugin_paths(robot_context(c, rf, path, c.diags), pp);
}

bool read_robot_name(const ReadContext& c, const YAML::Node& r, Fleet& f, Robot& rb) {
  const YAML::Node n = r["name"];
  if (!n) {
    c.error(r, "robot without `name:`");
    return false;
  }
  auto t = get_string(c, n, "robot name");
  if (!t) return false;
  rb.name = *t;
  if (!is_identifier(rb.name) || rb.name == "world") {
    c.report(c.error_at(n).about("robot name '" + rb.name + "' is not valid").expecting(
        "[A-Za-z_][A-Za-z0-9_]*, not 'world'"));
    return false;
  }
  if (f.name_marks.count(rb.name)) {
    c.error(n, "duplicate robot name '" + rb.name + "' (first at " + f.name_marks[rb.name].str() + ")");
    return false;
  }
  f.name_marks[rb.name] = c.mark(n);
  return true;
}

void read_robot_id(const ReadContext& c, const YAML::Node& r, Fleet& f, Robot& rb) {
  const YAML::Node x = r["id"];
  if (!x) {
    c.error(r, "robot '" + rb.name + "' without `id:` (an integer >= 1, unique in the fleet)");
    return;
  }
  auto v = get_int(c, x, "robot id", 1);
  if (!v) return;
  if (*v > 0xFFFFFFFFLL) {
    c.report(c.error_at(x).about("robot id").expecting("an integer in [1, 4294967295]").but_got(x.Scalar()));
  } else if (f.ids.count(*v)) {
    c.report(c.error_at(x).saying("duplicate robot id " + std::to_string(*v) + " (already used by robot '" +
                                  f.ids[*v] + "')").with_fix("robot ids must be unique"));
  } else {
    f.ids[*v] = rb.name;
    rb.id = static_cast<std::uint32_t>(*v);
  }
}

void read_robot(const ReadContext& c, const YAML::Node& r, Fleet& f) {
  if (!r.IsMap()) {
    c.report(c.error_at(r).about("robot").expecting("{name, id, pipeline, overrides}").but_got(kind_of(r)));
    return;
  }
  check_keys(c, r, {"name", "id", "pipeline", "overrides"}, "robot");
  Robot rb;
  rb.y = r;
  bool ok = read_robot_name(c, r, f, rb);
  read_robot_id(c, r, f, rb);
  if (auto p = r["pipeline"]) {
    if (auto t = get_string(c, p, "robot pipeline")) {
      rb.file = c.resolve(*t);
      read_robot_file(c, p, rb.file, f);
    } else {
      ok = false;
    }
  } else {
    c.error(r, "robot '" + rb.name + "' without `pipeline:` (a pipeline file, relative to this fleet file)");
  }
  if (!ok) return;
  f.robots.push_back(rb);
  f.robot_names.push_back(rb.name);
}

void read_robots(const ReadContext& c, const YAML::Node& root, Fleet& f) {
  const YAML::Node rs = root["robots"];
  if (!rs) {
    c.error(root, "missing `robots:`: a fleet needs a list of robots");
    return;
  }
  if (!rs.IsSequence()) {
    c.report(c.error_at(rs).about("robots").expecting("a list of {name, id, pipeline, overrides}").but_got(
        kind_of(rs)));
    return;
  }
  for (std::size_t i = 0; i < rs.size(); ++i) read_robot(c, rs[i], f);
}

void read_world(const ReadContext& c, const YAML::Node& root, const Fleet& f, PipelineSpec& spec) {
  const Scope world{"world/", 0, true, &f.robot_names};
  if (auto w = root["world"]) {
    if (!w.IsMap()) {
      c.report(c.error_at(w).about("world").expecting("a map with `nodes:`").but_got(kind_of(w)));
    } else {
      check_keys(c, w, {"nodes"}, "world");
      if (auto n = w["nodes"]) read_nodes(c, n, world, spec.nodes);
    }
  }
  if (auto t = root["transport"])
    if (auto n = read_node(c, t, world, "transport")) spec.nodes.push_back(std::move(*n));
}

/// The robot file's executors join the fleet's; a name declared twice keeps the first.
void merge_executors(const ReadContext& rc, const YAML::Node& x, PipelineSpec& spec) {
  std::vector<ExecutorSpec> ex;
  read_executors(rc, x, ex);
  for (auto& e : ex) {
    auto it = std::find_if(spec.executors.begin(), spec.executors.end(),
                           [&](const ExecutorSpec& o) { return o.name == e.name; });
    if (it == spec.executors.end())
      spec.executors.push_back(e);
    else if (it->threads != e.threads)
      rc.diags->warning(e.mark, "executor '" + e.name + "' is also declared at " + it->mark.str() + " with " +
                                    std::to_string(it->threads) + " threads; that one is used");
  }
}

/// One robot's nodes, qualified "<robot>/<name>", with its overrides applied.
void expand_robot(const ReadContext& c, const Robot& rb, Fleet& f, PipelineSpec& spec) {
  auto fit = f.files.find(rb.file);
  if (fit == f.files.end() || !fit->second.root) return;
  RobotFile& rf = fit->second;
  // A file shared by several robots reports its own (syntax-level) errors once.
  Diagnostics scratch;
  const ReadContext rc = robot_context(c, rf, rb.file, rf.expanded_once ? &scratch : c.diags);
  const YAML::Node& y = *rf.root;
  if (!rf.expanded_once) {
    check_keys(rc, y, kPipelineKeys, "pipeline file");
    if (auto x = y["executors"]) merge_executors(rc, x, spec);
  }
  std::optional<ErrorPolicy> robot_on_error;
  if (auto x = y["on_error"]) robot_on_error = get_enum(rc, x, "on_error", kErrorPolicies);
  rf.expanded_once = true;
  std::vector<NodeSpec> nodes;
  const Scope s{rb.name + "/", rb.id, false, nullptr};
  if (auto x = y["nodes"])
    read_nodes(rc, x, s, nodes);
  else
    rc.error(y, "missing `nodes:`: a pipeline needs a list of nodes");
  for (auto& n : nodes)
    if (!n.on_error && robot_on_error) n.on_error = robot_on_error;
  if (auto ov = rb.y["overrides"]) {
    if (!ov.IsMap()) {
      c.report(c.error_at(ov).about("overrides").expecting("a map {\"<node>.<param>\": value}").but_got(kind_of(ov)));
    } else {
      OverrideTarget target{&nodes, s.prefix, " of robot '" + rb.name + "'", rf.shown, false};
      apply_overrides(c, ov, *c.registry, target);
    }
  }
  for (auto& n : nodes) spec.nodes.push_back(std::move(n));
}

}  // namespace

void read_fleet_file(const ReadContext& c, const YAML::Node& root, PipelineSpec& spec) {
  check_keys(c, root, kFleetKeys, "fleet file");
  if (auto x = root["plugin_paths"]) read_plugin_paths(c, x);
  if (auto n = get_string(c, root["fleet"], "fleet")) spec.name = *n;
  read_run_settings(c, root, spec);
  // Robots first: their names qualify nodes and feed "*/node.port" in the world.
  Fleet f;
  read_robots(c, root, f);
  read_world(c, root, f, spec);
  for (const auto& rb : f.robots) expand_robot(c, rb, f, spec);
}

}  // namespace mcdt::config_detail
