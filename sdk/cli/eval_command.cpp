#include "eval_command.hpp"

#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <fmt/core.h>

#include <mcdt/eval/experiment.hpp>

namespace mcdt::cli {

namespace {

template <class T>
void keep_only(std::vector<T>& items, const std::vector<std::string>& names) {
  if (names.empty()) return;
  items.erase(std::remove_if(items.begin(), items.end(),
                             [&](const T& x) { return std::find(names.begin(), names.end(), x.name) == names.end(); }),
              items.end());
}

}  // namespace

int run_eval(const EvalArgs& args) {
  auto loaded = eval::load_evaluation_file(args.file);
  if (!loaded) {
    fmt::print(stderr, "error: {}\n", loaded.status().message());
    return 1;
  }
  eval::EvaluationSpec spec = std::move(*loaded);
  if (args.seeds) {
    if (*args.seeds < 1) {
      fmt::print(stderr, "error: --seeds must be >= 1\n");
      return 1;
    }
    spec.seeds = *args.seeds;
  }
  if (args.duration) {
    if (!(std::isfinite(*args.duration) && *args.duration > 0)) {
      fmt::print(stderr, "error: --duration must be a positive number of seconds\n");
      return 1;
    }
    spec.duration_s = *args.duration;
  }
  for (const auto& o : args.overlays) spec.overlays.push_back(std::filesystem::absolute(o).string());
  keep_only(spec.scenarios, args.scenarios);
  keep_only(spec.datasets, args.datasets);
  if (spec.scenarios.empty() || spec.datasets.empty()) {
    fmt::print(stderr, "error: the --scenario/--dataset filters leave nothing to run\n");
    return 1;
  }
  const int jobs = args.jobs > 0 ? args.jobs : std::max(1u, std::thread::hardware_concurrency());
  const int total = static_cast<int>(spec.scenarios.size() * spec.datasets.size()) * spec.seeds;
  fmt::print(stderr, "[mcdt eval] {}: {} runs of {:.0f} s on {} thread{}\n", spec.name, total, spec.duration_s, jobs,
             jobs == 1 ? "" : "s");
  ProgressLine line(isatty(fileno(stderr)) != 0);
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](int done, int all) { line.update(done, all, "runs"); };
  auto runs = eval::run_all(spec, jobs, args.out_dir + "/flights", progress, args.plugin_paths, args.out_dir);
  line.finish();
  fmt::print(stderr, "[mcdt eval] {} runs in {}\n", total,
             duration_text(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));

  if (auto st = eval::write_report(spec, runs, args.out_dir); !st.ok()) {
    fmt::print(stderr, "error: {}\n", st.message());
    return 1;
  }
  int failed = 0;
  for (const auto& r : runs)
    if (!r.status.ok()) {
      if (failed++ < 5)
        fmt::print(stderr, "run {} / {} / seed {} failed: {}\n", r.scenario, r.dataset, r.seed, r.status.message());
    }
  std::ifstream md(args.out_dir + "/results.md");
  std::cout << md.rdbuf() << std::flush;
  fmt::print(stderr, "[mcdt eval] wrote {0}/index.html, {0}/results.md, results.csv, plots/ and maps/\n", args.out_dir);
  return failed ? 2 : 0;
}

}  // namespace mcdt::cli
