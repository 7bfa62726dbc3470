#pragma once
// `mcdt eval`: the paper's experiment matrix in deterministic simulation.

#include <optional>
#include <string>
#include <vector>

namespace mcdt::cli {

struct EvalArgs {
  std::string file;
  std::string out_dir = "eval-out";
  std::optional<int> seeds;
  std::optional<double> duration;
  int jobs = 0;  ///< 0: one per core
  std::vector<std::string> scenarios, datasets;  ///< filters; empty: all
  std::vector<std::string> plugin_paths;
  std::vector<std::string> overlays;  ///< applied to every run, before the dataset's own
};

/// Exit codes: 0 all runs succeeded, 1 bad arguments or evaluation file, 2 a run failed.
int run_eval(const EvalArgs& args);

}  // namespace mcdt::cli
