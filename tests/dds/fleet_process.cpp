#include "fleet_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

namespace mcdt::testing {

Process spawn_mcdt(const std::vector<std::string>& args, const std::string& log) {
  Process p;
  p.log = log;
  p.pid = fork();
  if (p.pid != 0) return p;
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  std::vector<char*> argv{const_cast<char*>(MCDT_CLI_PATH)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(MCDT_CLI_PATH, argv.data());
  _exit(127);
}

bool wait_all(const std::vector<Process>& procs, double timeout_s, std::vector<int>* exit_codes) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::vector<bool> done(procs.size(), false);
  std::vector<int> codes(procs.size(), -1);
  for (;;) {
    bool all = true;
    for (std::size_t i = 0; i < procs.size(); ++i) {
      if (done[i]) continue;
      int status = 0;
      if (waitpid(procs[i].pid, &status, WNOHANG) == procs[i].pid) {
        done[i] = true;
        codes[i] = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      } else {
        all = false;
      }
    }
    if (exit_codes) *exit_codes = codes;
    if (all) return true;
    if (std::chrono::steady_clock::now() > end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (std::size_t i = 0; i < procs.size(); ++i)
    if (!done[i]) kill_hard(procs[i]);
  return false;
}

void kill_hard(const Process& p) {
  kill(p.pid, SIGKILL);
  int status = 0;
  waitpid(p.pid, &status, 0);
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

namespace {
template <class T, class F>
std::map<unsigned, T> score_column(const std::string& log, F pick) {
  std::map<unsigned, T> out;
  const auto at = log.find("Tracking against the simulator's truth:");
  if (at == std::string::npos) return out;
  std::istringstream in(log.substr(at));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);  // header
  unsigned robot = 0;
  unsigned long samples = 0;
  double rms2 = 0, rms3 = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    if (!(row >> robot >> samples >> rms2 >> rms3)) break;
    out[robot] = pick(samples, rms3);
  }
  return out;
}
}  // namespace

std::map<unsigned, double> tracking_rms_3d(const std::string& log) {
  return score_column<double>(log, [](unsigned long, double rms) { return rms; });
}

std::map<unsigned, unsigned long> tracking_samples(const std::string& log) {
  return score_column<unsigned long>(log, [](unsigned long n, double) { return n; });
}

std::optional<double> json_number(const std::string& file, const std::string& key) {
  const std::string text = read_file(file);
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) return std::nullopt;
  return std::stod(m[1]);
}

std::string make_temp_dir(const std::string& prefix) {
  std::string t = (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + std::string("/") + prefix + "XXXXXX";
  return mkdtemp(t.data()) ? t : std::string();
}

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int test_domain(int k) { return 1 + (static_cast<int>(getpid()) * 7 + 101 + k) % 200; }

}  // namespace mcdt::testing
