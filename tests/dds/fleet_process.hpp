#pragma once
// Runs `mcdt` processes for the multi-process tests: spawn with output to a log file,
// wait with a bound (killed past it), and read what they report.

#include <sys/types.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mcdt::testing {

struct Process {
  pid_t pid = -1;
  std::string log;
};

/// Starts MCDT_CLI_PATH with `args`, stdout and stderr to `log`.
Process spawn_mcdt(const std::vector<std::string>& args, const std::string& log);
/// Waits for every process until `timeout_s`; kills the rest (SIGKILL) and returns false
/// then. `exit_codes` (if given) gets each one's exit code (-1: killed or signalled).
bool wait_all(const std::vector<Process>& procs, double timeout_s, std::vector<int>* exit_codes = nullptr);
void kill_hard(const Process& p);

/// The track_score table of a log: robot id -> RMS 3D (m).
std::map<unsigned, double> tracking_rms_3d(const std::string& log);
/// robot id -> track samples scored.
std::map<unsigned, unsigned long> tracking_samples(const std::string& log);
/// A top-level number of a flat-ish JSON file ("accepted": 12); none when absent.
std::optional<double> json_number(const std::string& file, const std::string& key);

std::string read_file(const std::string& path);
std::string make_temp_dir(const std::string& prefix);
double unix_now_s();
/// A domain id for this test process, `k` telling tests apart.
int test_domain(int k);

}  // namespace mcdt::testing
