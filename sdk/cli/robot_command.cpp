#include "robot_command.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <map>
#include <set>
#include <thread>

#include <fmt/core.h>

namespace mcdt::cli {

namespace {

std::string robot_of(const std::string& node_name) {
  const auto slash = node_name.find('/');
  return slash == std::string::npos ? std::string() : node_name.substr(0, slash);
}

/// "world/bus" + "out" -> "world_bus_out": a DDS topic and node name part.
std::string sanitize(const std::string& node, const std::string& port) {
  std::string s = node + "_" + port;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// Every declared default, then `overrides` (each checked against its ParamSpec).
Result<Params> make_params(const NodeDescriptor& d, const std::map<std::string, ParamValue>& overrides) {
  Params p;
  for (const ParamSpec& s : d.params())
    if (s.default_value) p.set(s.name, *s.default_value);
  for (const auto& [name, value] : overrides) {
    auto spec = std::find_if(d.params().begin(), d.params().end(), [&](const ParamSpec& s) { return s.name == name; });
    if (spec == d.params().end()) return Internal(d.type_name() + " has no parameter " + name);
    auto checked = check_param(*spec, value);
    if (auto* err = std::get_if<ParamError>(&checked)) return InvalidArgument(d.type_name() + "." + name + ": " + err->str());
    p.set(name, std::get<ParamValue>(checked));
  }
  return p;
}

bool declares(const NodeDescriptor& d, const std::string& param) {
  return std::any_of(d.params().begin(), d.params().end(), [&](const ParamSpec& s) { return s.name == param; });
}

const PortSpec* output_port(const NodeDescriptor& d, const std::string& name) {
  for (const auto& p : d.outputs())
    if (p.name == name) return &p;
  return nullptr;
}

/// The registered dds_* bridge whose `in` port carries `type_id`.
const NodeDescriptor* bridge_for(const PluginRegistry& reg, const std::string& type_id) {
  for (const auto& t : reg.node_types()) {
    if (t.rfind("dds_", 0) != 0) continue;
    const NodeDescriptor* d = reg.find(t);
    if (d && d->kind() == NodeKind::kTransport && !d->inputs().empty() && d->inputs()[0].type_id == type_id) return d;
  }
  return nullptr;
}

struct Fleet {
  std::map<std::string, std::uint32_t> robots;  ///< name -> id
  std::vector<double> ids() const {
    std::vector<double> v;
    for (const auto& [name, id] : robots) v.push_back(id);
    return v;
  }
};

Fleet fleet_of(const PipelineSpec& spec) {
  Fleet f;
  for (const auto& n : spec.nodes)
    if (n.robot_id != 0) f.robots[robot_of(n.name)] = n.robot_id;
  return f;
}

class RobotCut {
 public:
  RobotCut(PipelineSpec& spec, const PluginRegistry& reg, const RobotArgs& args, const Fleet& fleet)
      : spec_(spec), reg_(reg), args_(args), fleet_(fleet), id_(fleet.robots.at(args.robot)) {}

  Status run() {
    std::set<std::string> kept;
    std::vector<NodeSpec> nodes;
    for (const auto& n : spec_.nodes)
      if (n.robot_id == 0 || n.robot_id == id_) {
        kept.insert(n.name);
        nodes.push_back(n);  // a copy: make_bridge() still looks producers up in spec_
      }
    for (auto& n : nodes) MCDT_RETURN_IF_ERROR(rewire(n, kept));
    for (auto& n : nodes)
      if (n.robot_id == 0) MCDT_RETURN_IF_ERROR(configure_world_node(n));
    for (auto& b : bridges_) nodes.push_back(std::move(b.second));
    spec_.nodes = std::move(nodes);
    spec_.mode = SchedulerMode::kRealtime;
    spec_.name += "." + args_.robot;
    return OkStatus();
  }

 private:
  Status rewire(NodeSpec& n, const std::set<std::string>& kept) {
    std::vector<InputBinding> inputs;
    for (auto& b : n.inputs) {
      if (b.external || kept.count(b.from_node)) {
        if (n.robot_id == id_ && b.accept == RobotFilter::kOthers) MCDT_RETURN_IF_ERROR(route_through_dds(b));
        inputs.push_back(std::move(b));
      } else if (n.robot_id == id_) {
        return InvalidArgument(fmt::format(
            "{} reads {}.{} of another robot directly; only streams through world nodes can cross processes "
            "(read them with `accept: others`)",
            n.name, b.from_node, b.from_port));
      }  // a world node's binding from another robot: that robot's process has it
    }
    n.inputs = std::move(inputs);
    return OkStatus();
  }

  Status route_through_dds(InputBinding& b) {
    const std::string stream = sanitize(b.from_node, b.from_port);
    auto it = bridges_.find(stream);
    if (it == bridges_.end()) {
      auto bridge = make_bridge(b, stream);
      if (!bridge) return bridge.status();
      it = bridges_.emplace(stream, std::move(*bridge)).first;
    }
    b.from_node = it->second.name;
    b.from_port = "out";
    return OkStatus();
  }

  Result<NodeSpec> make_bridge(const InputBinding& b, const std::string& stream) {
    const NodeSpec* producer = spec_.find_node(b.from_node);
    const NodeDescriptor* pd = producer ? reg_.find(producer->type) : nullptr;
    const PortSpec* out = pd ? output_port(*pd, b.from_port) : nullptr;
    if (!out) return Internal("no output " + b.from_node + "." + b.from_port);
    const NodeDescriptor* bd = bridge_for(reg_, out->type_id);
    if (!bd)
      return Unavailable(fmt::format("{}.{} ({}) crosses robots, but no dds_* transport carries {} (is the dds "
                                       "plugin built? Cyclone DDS is optional)",
                                       b.from_node, b.from_port, out->type_id, out->type_id));
    std::map<std::string, ParamValue> o{{"domain_id", ParamValue{args_.domain_id}},
                                        {"team", ParamValue{args_.team}},
                                        {"topic", ParamValue{"mcdt_" + stream}},
                                        {"network", ParamValue{args_.network}},
                                        {"robot_ids", ParamValue{fleet_.ids()}},
                                        {"security", ParamValue{args_.security}},
                                        {"loss", ParamValue{args_.loss}},
                                        {"latency_ms", ParamValue{args_.latency_ms}},
                                        {"jitter_ms", ParamValue{args_.jitter_ms}},
                                        {"clock_offset_ms", ParamValue{args_.clock_offset_ms}}};
    if (!args_.stats_dir.empty()) o["stats_file"] = args_.stats_dir + "/" + args_.robot + "." + stream + ".json";
    auto params = make_params(*bd, o);
    if (!params) return params.status();
    NodeSpec n;
    n.name = args_.robot + "/dds_" + stream;
    n.type = bd->type_name();
    n.params = std::move(*params);
    n.robot_id = id_;
    n.tick_hz = args_.receive_hz;
    InputBinding in;
    in.port = "in";
    in.from_node = b.from_node;
    in.from_port = b.from_port;
    in.policy = InputPolicy::kQueue;
    in.queue_size = 64;
    in.accept = RobotFilter::kOwn;
    n.inputs.push_back(in);
    return n;
  }

  Status configure_world_node(NodeSpec& n) {
    const NodeDescriptor* d = reg_.find(n.type);
    if (!d) return NotFound("node type " + n.type);
    if (declares(*d, "publish_robot_ids")) n.params.set("publish_robot_ids", std::vector<double>{double(id_)});
    if (declares(*d, "epoch_unix_s")) n.params.set("epoch_unix_s", *args_.epoch_unix_s);
    return OkStatus();
  }

  PipelineSpec& spec_;
  const PluginRegistry& reg_;
  const RobotArgs& args_;
  const Fleet& fleet_;
  std::uint32_t id_;
  std::map<std::string, NodeSpec> bridges_;
};

}  // namespace

void add_robot_options(CLI::App* run, RobotArgs& a) {
  run->add_option("--robot", a.robot, "Run only this robot of the fleet; teammates through DDS")->type_name("NAME");
  run->add_option("--domain", a.domain_id, "--robot: DDS domain id")->check(CLI::Range(0, 230));
  run->add_option("--team", a.team, "--robot: team name (DDS partition)");
  run->add_option("--epoch", a.epoch_unix_s, "--robot: the fleet's start, UNIX seconds (default: now)");
  run->add_option("--network", a.network, "--robot: loopback (127.0.0.1 only) or system ($CYCLONEDDS_URI)")
      ->check(CLI::IsMember({"loopback", "system"}));
  run->add_option("--security", a.security, "--robot: DDS Security XML file (scripts/make_dds_security.sh)");
  run->add_option("--dds-stats", a.stats_dir, "--robot: write each bridge's counters as JSON into DIR")
      ->type_name("DIR");
  run->add_option("--receive-hz", a.receive_hz, "--robot: how often bridges take received samples")
      ->check(CLI::Range(1.0, 10000.0));
  run->add_option("--dds-loss", a.loss, "--robot: fault model, loss probability")->check(CLI::Range(0.0, 1.0));
  run->add_option("--dds-latency-ms", a.latency_ms, "--robot: fault model, added delay")->check(CLI::Range(0.0, 60000.0));
  run->add_option("--dds-jitter-ms", a.jitter_ms, "--robot: fault model, delay jitter")->check(CLI::Range(0.0, 60000.0));
  run->add_option("--clock-offset-ms", a.clock_offset_ms, "--robot: fault injection, this robot's clock error")
      ->check(CLI::Range(-1e6, 1e6));
}

Status make_robot_process(PipelineSpec& spec, const PluginRegistry& registry, RobotArgs& args,
                          const std::string& mode_override) {
  if (mode_override == "deterministic")
    return InvalidArgument("one robot per process needs realtime mode (its teammates are other processes on the "
                           "wall clock); drop --mode deterministic");
  const Fleet fleet = fleet_of(spec);
  if (fleet.robots.empty()) return InvalidArgument(spec.file + ": --robot needs a fleet file (with robots:)");
  if (!fleet.robots.count(args.robot)) {
    std::string names;
    for (const auto& [name, id] : fleet.robots) names += (names.empty() ? "" : ", ") + name;
    return InvalidArgument(fmt::format("{}: no robot '{}' in the fleet (robots: {})", spec.file, args.robot, names));
  }
  if (!args.epoch_unix_s) args.epoch_unix_s = unix_now_s();
  return RobotCut(spec, registry, args, fleet).run();
}

void wait_for_fleet_start(const RobotArgs& args) {
  if (!args.active() || !args.epoch_unix_s) return;
  const double ahead = *args.epoch_unix_s - unix_now_s();
  if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
}

}  // namespace mcdt::cli
