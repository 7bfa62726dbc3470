#pragma once
// `mcdt run FLEET.yaml --robot NAME`: one robot of a fleet as its own process, its
// teammates reached only through DDS (plugins/transport/dds, docs/distributed.md).

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <mcdt/pipeline_spec.hpp>
#include <mcdt/plugin_host.hpp>
#include <mcdt/status.hpp>

namespace mcdt::cli {

struct RobotArgs {
  std::string robot;           ///< empty: the whole fleet in this process (as before)
  std::int64_t domain_id = 0;  ///< DDS domain
  std::string team = "mcdt";   ///< DDS partition
  std::optional<double> epoch_unix_s;  ///< the fleet's shared start; none: now
  std::string network = "loopback";
  std::string security;        ///< Cyclone <Security> XML fragment file (docs/distributed.md)
  std::string stats_dir;       ///< bridges write <robot>.<bridge>.json here
  double receive_hz = 500;     ///< how often the bridges take received samples
  double loss = 0, latency_ms = 0, jitter_ms = 0;  ///< fault model on the DDS path
  double clock_offset_ms = 0;  ///< fault injection: this robot's clock error

  bool active() const { return !robot.empty(); }
};

/// Adds --robot, --domain, --team, --epoch, --network, --security, --dds-stats,
/// --receive-hz, --dds-loss, --dds-latency-ms, --dds-jitter-ms, --clock-offset-ms to `run`.
void add_robot_options(CLI::App* run, RobotArgs& args);

/// Cuts robot `args.robot` out of a fleet spec, in place: keeps the world nodes and that
/// robot's nodes; every stream the robot reads from teammates (an input with
/// `accept: others` from a world node) now comes from a DDS bridge that also publishes
/// this robot's own packets of that stream; world nodes stop taking other robots'
/// packets; a world node declaring `publish_robot_ids` / `epoch_unix_s` gets this robot
/// and the fleet's start. The mode becomes realtime; `mode_override` (--mode) must not
/// ask for deterministic.
Status make_robot_process(PipelineSpec& spec, const PluginRegistry& registry, RobotArgs& args,
                          const std::string& mode_override);

/// Sleeps until the fleet's start time when it is still ahead (every process of a
/// launched fleet starts its clock together).
void wait_for_fleet_start(const RobotArgs& args);

}  // namespace mcdt::cli
