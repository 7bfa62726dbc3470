#include "launch_command.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <map>

#include <fmt/core.h>

#include <mcdt/config.hpp>
#include <mcdt/plugin_host.hpp>

namespace mcdt::cli {

namespace {

volatile std::sig_atomic_t g_stop_requested = 0;
extern "C" void on_launch_signal(int) { g_stop_requested = 1; }

/// The fleet's robot names, in file order.
std::vector<std::string> robot_names(const LaunchArgs& a) {
  PluginRegistry reg;
  (void)reg.load_default_paths();
  for (const auto& p : a.plugin_paths) (void)reg.load_directory(p);
  Diagnostics diags;
  auto spec = load_config_file(a.file, reg, diags);
  for (const auto& d : diags.all()) fmt::print(stderr, "{}\n", d.str());
  std::vector<std::string> names;
  if (!spec) return names;
  for (const auto& n : (*spec)->nodes) {
    const auto slash = n.name.find('/');
    if (n.robot_id == 0 || slash == std::string::npos) continue;
    const std::string r = n.name.substr(0, slash);
    if (std::find(names.begin(), names.end(), r) == names.end()) names.push_back(r);
  }
  return names;
}

std::vector<std::string> robot_argv(const LaunchArgs& a, const std::string& robot, double epoch) {
  std::vector<std::string> v{"mcdt", "run", a.file, "--robot", robot, "--epoch", fmt::format("{:.6f}", epoch),
                             "--domain", std::to_string(a.domain_id), "--team", a.team};
  if (a.seed) v.insert(v.end(), {"--seed", std::to_string(*a.seed)});
  if (a.duration) v.insert(v.end(), {"--duration", fmt::format("{}", *a.duration)});
  if (!a.stats_dir.empty()) v.insert(v.end(), {"--dds-stats", a.stats_dir});
  for (const auto& p : a.plugin_paths) v.insert(v.end(), {"--plugin-path", p});
  v.insert(v.end(), a.extra.begin(), a.extra.end());
  return v;
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log_file) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  if (!log_file.empty()) {
    const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
  }
  std::vector<char*> argv;
  for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  execv("/proc/self/exe", argv.data());
  _exit(127);
}

}  // namespace

CLI::App* add_launch_command(CLI::App& app, LaunchArgs& a) {
  auto* cmd = app.add_subcommand("launch", "Run every robot of a fleet as its own process (DDS between them)");
  cmd->add_option("FILE", a.file, "Fleet YAML file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--seed", a.seed, "Override the file's seed");
  cmd->add_option("--duration", a.duration, "Run length, wall seconds")->type_name("S");
  cmd->add_option("--domain", a.domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  cmd->add_option("--team", a.team, "Team name (DDS partition)");
  cmd->add_option("--log-dir", a.log_dir, "Write each robot's output to DIR/<robot>.log")->type_name("DIR");
  cmd->add_option("--dds-stats", a.stats_dir, "Each bridge writes its counters as JSON into DIR")->type_name("DIR");
  cmd->add_option("--start-delay", a.start_delay_s, "Seconds until the shared start (time to load)")
      ->check(CLI::Range(0.0, 600.0));
  cmd->add_option("--plugin-path,-P", a.plugin_paths, "Also load plugins from DIR; repeatable")->allow_extra_args(false);
  cmd->add_option("extra", a.extra, "After --: more `mcdt run` options for every robot");
  return cmd;
}

int run_launch(const LaunchArgs& a) {
  const auto robots = robot_names(a);
  if (robots.empty()) {
    fmt::print(stderr, "error: {}: not a fleet file with robots\n", a.file);
    return 1;
  }
  const double epoch =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() + a.start_delay_s;
  std::signal(SIGINT, on_launch_signal);
  std::signal(SIGTERM, on_launch_signal);
  std::map<pid_t, std::string> running;
  for (const auto& r : robots) {
    const std::string log = a.log_dir.empty() ? std::string() : a.log_dir + "/" + r + ".log";
    const pid_t pid = spawn(robot_argv(a, r, epoch), log);
    if (pid < 0) {
      fmt::print(stderr, "error: cannot start the process of {}\n", r);
      g_stop_requested = 1;
      break;
    }
    running[pid] = r;
    fmt::print(stderr, "[launch] {}: pid {}{}\n", r, pid, log.empty() ? "" : ", log " + log);
  }
  int result = 0;
  bool stopping = false;
  while (!running.empty()) {
    if (g_stop_requested && !stopping) {  // stop them together
      stopping = true;
      for (const auto& [pid, name] : running) kill(pid, SIGTERM);
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      usleep(20000);
      continue;
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 2;
    fmt::print(stderr, "[launch] {} exited with {}\n", running[pid], code);
    running.erase(pid);
    if (code != 0 && result == 0) {
      result = code;
      g_stop_requested = 1;  // one robot failed: the fleet stops
    }
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return result;
}

}  // namespace mcdt::cli
