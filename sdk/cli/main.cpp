// mcdt: the command line tool.
//
//   mcdt run FILE [--seed N] [--duration S] [--mode deterministic|realtime] [--overlay FILE]...
//                 [--plugin-path DIR]... [--report DIR]
//   mcdt validate FILE [--overlay FILE]... [--plugin-path DIR]...
//   mcdt plugins [--plugin-path DIR]...
//   mcdt inspect TYPE [--plugin-path DIR]...
//   mcdt run FLEET --robot NAME [--domain D] [--team T] [--epoch UNIX_S] ...   (robot_command.hpp)
//   mcdt launch FLEET [--duration S] [--log-dir DIR] [-- RUN OPTIONS]        (launch_command.hpp)
//   mcdt eval FILE [--seeds N] [--jobs J] [--out DIR] [--duration S] [--scenario NAME]... [--dataset NAME]...
//             [--overlay FILE]...
//
// Exit codes: 0 success; 1 usage, configuration or lookup error (nothing ran);
// 2 the run started and failed.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include <mcdt/config.hpp>
#include <mcdt/engine.hpp>
#include <mcdt/log.hpp>
#include <mcdt/plugin_host.hpp>
#include <mcdt/version.hpp>

#include "eval_command.hpp"
#include "launch_command.hpp"
#include "progress.hpp"
#include "report_command.hpp"
#include "robot_command.hpp"

namespace fs = std::filesystem;

namespace {

struct Common {
  std::vector<std::string> plugin_paths;
  std::vector<std::string> overlays;
  bool no_default_plugins = false;
};

void add_common(CLI::App* cmd, Common& c) {
  cmd->add_option("--plugin-path,-P", c.plugin_paths, "Also load plugins from DIR (or one .so file); repeatable")
      ->type_name("DIR")
      ->allow_extra_args(false);
  cmd->add_flag("--no-default-plugins", c.no_default_plugins,
                "Do not load $MCDT_PLUGIN_PATH and the SDK's plugin directory");
}

/// Loads the default plugin paths and the --plugin-path ones. Errors only for a
/// --plugin-path that does not exist.
bool load_plugins(mcdt::PluginRegistry& reg, const Common& c) {
  if (!c.no_default_plugins) (void)reg.load_default_paths();
  bool ok = true;
  for (const auto& p : c.plugin_paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      mcdt::Status st = reg.load_directory(p);
      if (!st.ok()) {
        fmt::print(stderr, "error: --plugin-path {}: {}\n", p, st.message());
        ok = false;
      }
    } else if (fs::is_regular_file(p, ec)) {
      mcdt::Status st = reg.load_library(p);
      if (!st.ok()) fmt::print(stderr, "warning: {}\n", st.message());
    } else {
      fmt::print(stderr, "error: --plugin-path {}: no such file or directory\n", p);
      ok = false;
    }
  }
  return ok;
}

void print_diagnostics(const mcdt::Diagnostics& d) {
  for (const auto& x : d.all()) fmt::print(stderr, "{}\n", x.str());
}

std::string num(double d) {
  std::string s = fmt::format("{:g}", d);
  return s;
}

/// Applies --overlay files in order; prints their diagnostics.
bool apply_overlays(mcdt::ValidatedPipeline& spec, const mcdt::PluginRegistry& reg, const Common& c) {
  for (const auto& o : c.overlays) {
    mcdt::Diagnostics d;
    mcdt::Status st = mcdt::apply_overlay_file(spec, o, reg, d);
    print_diagnostics(d);
    if (!st.ok()) {
      fmt::print(stderr, "error: {}\n", st.message());
      return false;
    }
  }
  return true;
}

// --- mcdt validate ---

int cmd_validate(const std::string& file, const Common& c) {
  mcdt::PluginRegistry reg;
  if (!load_plugins(reg, c)) return 1;
  mcdt::Diagnostics diags;
  auto spec = mcdt::load_config_file(file, reg, diags);
  print_diagnostics(diags);
  if (!spec) {
    std::size_t errors = 0;
    for (const auto& d : diags.all()) errors += d.severity == mcdt::Diagnostic::Severity::kError;
    fmt::print(stderr, "{}: invalid: {} error{}\n", file, errors, errors == 1 ? "" : "s");
    return 1;
  }
  if (!apply_overlays(*spec, reg, c)) return 1;
  const mcdt::PipelineSpec& s = spec->spec();
  std::size_t edges = 0;
  for (const auto& n : s.nodes) edges += n.inputs.size();
  fmt::print("{}: OK: {} '{}', {} nodes, {} edges, {} mode\n", file,
             std::any_of(s.nodes.begin(), s.nodes.end(), [](const mcdt::NodeSpec& n) { return n.robot_id != 0; })
                 ? "fleet"
                 : "pipeline",
             s.name, s.nodes.size(), edges, mcdt::to_string(s.mode));
  return 0;
}

// --- mcdt plugins ---

int cmd_plugins(const Common& c) {
  mcdt::PluginRegistry reg;
  bool ok = load_plugins(reg, c);
  const auto& plugins = reg.plugins();
  fmt::print("Loaded plugin libraries ({}):\n", plugins.size());
  if (plugins.empty()) fmt::print("  none. Searched: $MCDT_PLUGIN_PATH and {}\n", mcdt::PluginRegistry::default_plugin_dir());
  for (const auto& p : plugins) {
    fmt::print("  {}  (SDK {}, {})\n    {}\n", p.name, p.sdk_version, p.toolchain, p.path);
    if (!p.description.empty()) fmt::print("    {}\n", p.description);
    std::string types;
    for (const auto& t : p.node_types) types += (types.empty() ? "" : ", ") + t;
    fmt::print("    node types: {}\n", types.empty() ? "none" : types);
  }
  const auto& refused = reg.refusals();
  if (!refused.empty()) {
    fmt::print("Refused ({}):\n", refused.size());
    for (const auto& r : refused) fmt::print("  {}\n    {}\n", r.path, r.reason.message());
  }
  return ok ? 0 : 1;
}

// --- mcdt inspect ---

std::string param_range(const mcdt::ParamSpec& p) {
  std::string s;
  if (!p.choices.empty()) {
    for (const auto& c : p.choices) s += (s.empty() ? "one of " : ", ") + c;
    return s;
  }
  if (p.min && p.max)
    s = "[" + num(*p.min) + ", " + num(*p.max) + "]";
  else if (p.min)
    s = ">= " + num(*p.min);
  else if (p.max)
    s = "<= " + num(*p.max);
  if (p.list_size) s += (s.empty() ? "" : ", ") + std::string("length ") + std::to_string(*p.list_size);
  return s;
}

int cmd_inspect(const std::string& type, const Common& c) {
  mcdt::PluginRegistry reg;
  if (!load_plugins(reg, c)) return 1;
  const mcdt::NodeDescriptor* d = reg.find(type);
  if (!d) {
    auto known = reg.node_types();
    std::string s = mcdt::did_you_mean(type, known);
    fmt::print(stderr, "error: unknown node type '{}'{}\n", type, s.empty() ? "" : "; did you mean '" + s + "'?");
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    fmt::print(stderr, "known node types: {}\n", list.empty() ? "none (no plugin loaded)" : list);
    if (!reg.refusals().empty()) fmt::print(stderr, "{} libraries were refused; see `mcdt plugins`\n", reg.refusals().size());
    return 1;
  }
  const mcdt::PluginInfo* info = reg.plugin_of(type);
  fmt::print("{}\n", d->type_name());
  fmt::print("  kind:    {}\n", mcdt::to_string(d->kind()));
  fmt::print("  doc:     {}\n", d->doc());
  if (info) {
    fmt::print("  plugin:  {} (SDK {})\n", info->name, info->sdk_version);
    fmt::print("  file:    {}\n", info->path);
  }
  auto width = [](const std::vector<mcdt::PortSpec>& ports) {
    std::size_t w = 4;
    for (const auto& p : ports) w = std::max(w, p.name.size());
    return w;
  };
  fmt::print("\nInputs:\n");
  if (d->inputs().empty()) fmt::print("  none\n");
  const std::size_t wi = width(d->inputs());
  for (std::size_t i = 0; i < d->inputs().size(); ++i) {
    const auto& p = d->inputs()[i];
    fmt::print("  {:<{}}  {:<24}  {}{}{}\n", p.name, wi, p.type_id, p.doc, p.optional ? "  (optional)" : "",
               i == 0 ? "  [default policy: trigger]" : "  [default policy: latest]");
  }
  fmt::print("\nOutputs:\n");
  if (d->outputs().empty()) fmt::print("  none\n");
  const std::size_t wo = width(d->outputs());
  for (const auto& p : d->outputs()) fmt::print("  {:<{}}  {:<24}  {}\n", p.name, wo, p.type_id, p.doc);
  fmt::print("\nParameters:\n");
  if (d->params().empty()) fmt::print("  none\n");
  std::size_t wp = 4;
  for (const auto& p : d->params()) wp = std::max(wp, p.name.size());
  for (const auto& p : d->params()) {
    std::string def = p.default_value ? mcdt::to_string(*p.default_value) : "(required)";
    std::string range = param_range(p);
    fmt::print("  {:<{}}  {:<11}  default {:<10}{}  {}\n", p.name, wp, mcdt::to_string(p.type), def,
               range.empty() ? "" : "  " + range, p.description);
  }
  return 0;
}

// --- mcdt run ---

std::atomic<mcdt::Engine*> g_engine{nullptr};

extern "C" void on_signal(int) {
  if (mcdt::Engine* e = g_engine.load()) e->stop();
}

void print_summary(const mcdt::RunSummary& s) {
  struct Row {
    std::string name, type, runs, dnr, errors, emitted, drops;
  };
  std::vector<Row> rows;
  rows.push_back({"node", "type", "runs", "did-not-run", "errors", "emitted", "drops (per input)"});
  for (const auto& n : s.nodes) {
    std::string drops;
    for (const auto& p : n.inputs) {
      drops += (drops.empty() ? "" : " ") + p.port + ":" + std::to_string(p.dropped);
      if (p.stale) drops += "(+" + std::to_string(p.stale) + " stale)";
    }
    rows.push_back({n.name, n.type, std::to_string(n.runs), std::to_string(n.did_not_run), std::to_string(n.errors),
                    std::to_string(n.emitted), drops.empty() ? "-" : drops});
  }
  std::size_t w[6] = {0, 0, 0, 0, 0, 0};
  for (const auto& r : rows) {
    w[0] = std::max(w[0], r.name.size());
    w[1] = std::max(w[1], r.type.size());
    w[2] = std::max(w[2], r.runs.size());
    w[3] = std::max(w[3], r.dnr.size());
    w[4] = std::max(w[4], r.errors.size());
    w[5] = std::max(w[5], r.emitted.size());
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    fmt::print("{:<{}}  {:<{}}  {:>{}}  {:>{}}  {:>{}}  {:>{}}  {}\n", r.name, w[0], r.type, w[1], r.runs, w[2], r.dnr,
               w[3], r.errors, w[4], r.emitted, w[5], r.drops);
    if (i == 0) {
      std::size_t total = w[0] + w[1] + w[2] + w[3] + w[4] + w[5] + 12 + r.drops.size();
      fmt::print("{}\n", std::string(total, '-'));
    }
  }
}

/// -v: why each node did not run, most frequent reasons first.
void print_did_not_run_reasons(const mcdt::RunSummary& s) {
  bool any = false;
  for (const auto& n : s.nodes) {
    if (n.did_not_run_reasons.empty()) continue;
    if (!any) fmt::print("\ndid-not-run reasons (most frequent first):\n");
    any = true;
    fmt::print("  {} ({}):", n.name, n.did_not_run);
    for (std::size_t i = 0; i < n.did_not_run_reasons.size(); ++i)
      fmt::print("{} {} x{}", i ? "," : "", n.did_not_run_reasons[i].reason, n.did_not_run_reasons[i].count);
    fmt::print("\n");
  }
}

int cmd_run(const std::string& file, const Common& c, std::optional<std::uint64_t> seed, std::optional<double> duration,
            const std::string& mode, const std::string& report_dir, mcdt::cli::RobotArgs& robot, bool verbose) {
  auto reg = std::make_shared<mcdt::PluginRegistry>();
  if (!load_plugins(*reg, c)) return 1;
  mcdt::Diagnostics diags;
  auto spec = mcdt::load_config_file(file, *reg, diags);
  print_diagnostics(diags);
  if (!spec) {
    fmt::print(stderr, "error: {}\n", spec.status().message());
    return 1;
  }
  if (!apply_overlays(*spec, *reg, c)) return 1;
  mcdt::PipelineSpec run_spec = std::move(*spec).release();  // --robot changes it; from_spec validates it
  if (robot.active())
    if (mcdt::Status st = mcdt::cli::make_robot_process(run_spec, *reg, robot, mode); !st.ok()) {
      fmt::print(stderr, "error: --robot {}: {}\n", robot.robot, st.message());
      return 1;
    }
  mcdt::EngineOptions opts;
  opts.load_default_plugins = false;  // already in `reg`
  opts.seed = seed;
  if (duration) {
    if (!std::isfinite(*duration) || *duration <= 0) {
      fmt::print(stderr, "error: --duration must be a positive number of seconds, got {}\n", *duration);
      return 1;
    }
    opts.duration = mcdt::from_seconds(*duration);
  }
  if (mode == "deterministic") opts.mode = mcdt::SchedulerMode::kDeterministic;
  if (mode == "realtime") opts.mode = mcdt::SchedulerMode::kRealtime;

  auto engine = mcdt::Engine::from_spec(std::move(run_spec), reg, opts);
  if (!engine) {
    fmt::print(stderr, "error: {}\n", engine.status().message());
    return 1;
  }
  mcdt::Engine& e = **engine;
  std::unique_ptr<mcdt::cli::RunReport> report;
  if (!report_dir.empty()) {
    auto r = mcdt::cli::RunReport::attach(e, report_dir);
    if (!r) {
      fmt::print(stderr, "error: {}\n", r.status().message());
      return 1;
    }
    report = std::move(*r);
  }
  mcdt::cli::ProgressLine line(isatty(fileno(stderr)) != 0);
  mcdt::cli::show_run_progress(e, line);
  g_engine = &e;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  mcdt::cli::wait_for_fleet_start(robot);
  mcdt::RunSummary summary = e.run();
  g_engine = nullptr;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  line.finish();

  std::fflush(stdout);
  fmt::print("\n");
  print_summary(summary);
  if (verbose) print_did_not_run_reasons(summary);
  const double sim = mcdt::seconds(summary.end_time);
  fmt::print("\n{} mode, simulated {:.3f} s in {:.3f} s wall (x{:.1f})\n", mcdt::to_string(e.mode()), sim,
             summary.wall_seconds, summary.wall_seconds > 0 ? sim / summary.wall_seconds : 0.0);
  if (!summary.errors.empty()) {
    fmt::print(stderr, "{} node error{}:\n", summary.errors.size(), summary.errors.size() == 1 ? "" : "s");
    const std::size_t shown = std::min<std::size_t>(summary.errors.size(), 10);
    for (std::size_t i = 0; i < shown; ++i) fmt::print(stderr, "  {}\n", summary.errors[i].str());
    if (shown < summary.errors.size()) fmt::print(stderr, "  ... and {} more\n", summary.errors.size() - shown);
  }
  if (!summary.status.ok()) {
    fmt::print(stderr, "error: run failed: {}\n", summary.status.message());
    return 2;
  }
  if (report) {
    std::fflush(stdout);
    if (mcdt::Status st = report->write(); !st.ok()) {
      fmt::print(stderr, "error: {}\n", st.message());
      return 2;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mcdt: multi-robot cooperative detection and tracking pipelines"};
  app.set_version_flag("--version", std::string("mcdt ") + mcdt::kSdkVersionString + " (plugin ABI " +
                                        std::to_string(mcdt::kPluginAbiVersion) + ", " + MCDT_TOOLCHAIN_TAG + ")");
  app.require_subcommand(1);
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "Debug logging, and after a run each node's did-not-run reasons");
  app.add_flag("-q,--quiet", quiet, "Only errors in the log");

  Common common;
  std::string file, type, mode;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;

  auto* run = app.add_subcommand("run", "Load, validate and run a pipeline or fleet file");
  run->add_option("FILE", file, "Pipeline or fleet YAML file")->required()->check(CLI::ExistingFile);
  run->add_option("--seed", seed, "Override the file's seed");
  run->add_option("--duration", duration, "Override the run length (simulated or wall seconds)")->type_name("S");
  run->add_option("--mode", mode, "Override the scheduler mode")->check(CLI::IsMember({"deterministic", "realtime"}));
  run->add_option("--overlay", common.overlays, "Apply an overlay file (an ablation) after loading; repeatable")
      ->type_name("FILE")
      ->allow_extra_args(false);
  std::string report_dir;
  run->add_option("--report", report_dir, "Write top-down maps (SVG) of a simulated fleet run into DIR")
      ->type_name("DIR");
  add_common(run, common);
  mcdt::cli::RobotArgs robot_args;
  mcdt::cli::add_robot_options(run, robot_args);

  auto* validate = app.add_subcommand("validate", "Only load and validate a file; print every diagnostic");
  validate->add_option("FILE", file, "Pipeline or fleet YAML file")->required();
  validate->add_option("--overlay", common.overlays, "Apply an overlay file after loading; repeatable")
      ->type_name("FILE")
      ->allow_extra_args(false);
  add_common(validate, common);

  auto* plugins = app.add_subcommand("plugins", "List plugin libraries: loaded ones and refused ones, with reasons");
  add_common(plugins, common);

  auto* inspect = app.add_subcommand("inspect", "Describe a node type: ports, parameters, docs");
  inspect->add_option("TYPE", type, "Node type name, e.g. gain")->required();
  add_common(inspect, common);

  mcdt::cli::EvalArgs eval_args;
  auto* eval = app.add_subcommand("eval", "Run the paper's experiment matrix; write tables and plots");
  eval->add_option("FILE", eval_args.file, "Evaluation YAML file, e.g. pipelines/eval/paper.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  eval->add_option("--seeds", eval_args.seeds, "Override the number of seeds");
  eval->add_option("--duration", eval_args.duration, "Override the simulated seconds per run")->type_name("S");
  eval->add_option("--jobs,-j", eval_args.jobs, "Runs in parallel (default: one per core)");
  eval->add_option("--out,-o", eval_args.out_dir, "Output folder for results.md, results.csv, plots/")
      ->capture_default_str();
  eval->add_option("--scenario", eval_args.scenarios, "Only this scenario; repeatable")->allow_extra_args(false);
  eval->add_option("--dataset", eval_args.datasets, "Only this dataset; repeatable")->allow_extra_args(false);
  eval->add_option("--overlay", eval_args.overlays, "Apply this overlay to every run (before the dataset's); repeatable")
      ->allow_extra_args(false);
  eval->add_option("--plugin-path,-P", eval_args.plugin_paths, "Also load plugins from DIR; repeatable")
      ->allow_extra_args(false);

  mcdt::cli::LaunchArgs launch_args;
  auto* launch = mcdt::cli::add_launch_command(app, launch_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  mcdt::set_log_level(verbose ? mcdt::LogLevel::kDebug : quiet ? mcdt::LogLevel::kError : mcdt::LogLevel::kWarning);
  spdlog::set_pattern("[%l] %v");

  if (*run) return cmd_run(file, common, seed, duration, mode, report_dir, robot_args, verbose);
  if (*validate) return cmd_validate(file, common);
  if (*plugins) return cmd_plugins(common);
  if (*inspect) return cmd_inspect(type, common);
  if (*eval) return mcdt::cli::run_eval(eval_args);
  if (*launch) return mcdt::cli::run_launch(launch_args);
  return 1;
}
