#pragma once
// `mcdt launch FLEET.yaml`: every robot of a fleet as its own `mcdt run --robot` process
// on this machine, started on one shared epoch, stopped together.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace mcdt::cli {

struct LaunchArgs {
  std::string file;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  std::int64_t domain_id = 0;
  std::string team = "mcdt";
  std::string log_dir;    ///< each robot's output goes to DIR/<robot>.log (empty: this terminal)
  std::string stats_dir;  ///< passed on as --dds-stats
  double start_delay_s = 2.0;  ///< epoch = now + this: time for every process to load
  std::vector<std::string> extra;  ///< more `mcdt run` arguments for every robot (after --)
  std::vector<std::string> plugin_paths;
};

CLI::App* add_launch_command(CLI::App& app, LaunchArgs& args);

/// Exit code: 0 when every robot's process exited 0, else the first failure's code (or 2).
int run_launch(const LaunchArgs& args);

}  // namespace mcdt::cli
