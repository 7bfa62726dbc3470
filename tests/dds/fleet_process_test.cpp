// Robots as separate `mcdt run --robot` processes on loopback DDS, against the same
// fleet in one realtime process. Every process is bounded in time (killed past it);
// each test has its own DDS domain and team names.

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <thread>

#include <gtest/gtest.h>

#include "fleet_process.hpp"

namespace mcdt::testing {
namespace {

const std::string kTwo = std::string(MCDT_SOURCE_DIR) + "/pipelines/two_drones_moving.yaml";
const std::string kThree = std::string(MCDT_SOURCE_DIR) + "/pipelines/three_drones_moving.yaml";
constexpr double kDurationS = 20;  // > one lap of the 3 m square at 1 m/s (12 s)
constexpr double kStartDelayS = 1.5;

struct FleetRun {
  std::vector<std::string> robots;
  std::string file, team, dir;
  int domain = 0;
  std::uint64_t seed = 1;
  double duration = kDurationS;
  std::vector<std::string> extra;  ///< more arguments for every robot
};

std::vector<std::string> robot_args(const FleetRun& f, const std::string& robot, double epoch, double duration) {
  std::vector<std::string> a{"run", f.file, "--robot", robot, "--seed", std::to_string(f.seed), "--duration",
                             std::to_string(duration), "--epoch", std::to_string(epoch), "--domain",
                             std::to_string(f.domain), "--team", f.team, "--dds-stats", f.dir};
  a.insert(a.end(), f.extra.begin(), f.extra.end());
  return a;
}

std::vector<Process> start_robots(const FleetRun& f, double epoch) {
  std::vector<Process> p;
  for (const auto& r : f.robots) p.push_back(spawn_mcdt(robot_args(f, r, epoch, f.duration), f.dir + "/" + r + ".log"));
  return p;
}

Process start_one_process(const std::string& file, std::uint64_t seed, const std::string& log) {
  return spawn_mcdt({"run", file, "--mode", "realtime", "--seed", std::to_string(seed), "--duration",
                     std::to_string(kDurationS)},
                    log);
}

/// Keeps a failed test's logs and stats for reading; removes them otherwise.
void remove_on_success(const std::string& dir) {
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

/// Mean of the robots' RMS 3D over the logs; NaN when a robot is missing.
double mean_rms(const std::vector<std::string>& logs, std::size_t robots) {
  std::vector<double> v;
  for (const auto& log : logs)
    for (const auto& [id, rms] : tracking_rms_3d(read_file(log))) v.push_back(rms);
  if (v.size() != robots) return std::nan("");
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// Fused RMS over `seeds` of N robots in N processes vs the fleet in one realtime process
/// (the two run side by side, on their own clocks).
void compare_with_one_process(const std::string& file, const std::vector<std::string>& robots, int domain_k) {
  // Realtime runs are not repeatable (thread timing decides which frames the detector
  // sees), so each seed's pair scatters: over 12 pairs of 20 s runs the relative
  // difference had sd 15 % (28 % with one 82 % outlier). The mean over n = 5 seeds has
  // sd 15-28 % / sqrt(5) = 7-12 %, so the 20 % bound sits 1.6-3 sd out.
  const std::vector<std::uint64_t> seeds{1, 2, 3, 4, 5};
  double sum_multi = 0, sum_one = 0;
  for (std::uint64_t seed : seeds) {
    FleetRun f{robots, file, "cmp" + std::to_string(getpid()), make_temp_dir("mcdt-dds-"), test_domain(domain_k), seed};
    ASSERT_FALSE(f.dir.empty());
    const double epoch = unix_now_s() + kStartDelayS;
    std::vector<Process> procs = start_robots(f, epoch);
    procs.push_back(start_one_process(file, seed, f.dir + "/one.log"));
    ASSERT_TRUE(wait_all(procs, kDurationS + kStartDelayS + 30)) << "a process ran past its bound";
    std::vector<std::string> logs;
    for (const auto& r : robots) logs.push_back(f.dir + "/" + r + ".log");
    const double multi = mean_rms(logs, robots.size()), one = mean_rms({f.dir + "/one.log"}, robots.size());
    ASSERT_TRUE(std::isfinite(multi) && std::isfinite(one)) << "no score in " << f.dir;
    for (const auto& r : robots) {
      auto acc = json_number(f.dir + "/" + r + ".world_bus_out.json", "accepted");
      ASSERT_TRUE(acc.has_value()) << r;
      EXPECT_GT(*acc, 0) << r << " received no teammate measurement";
    }
    std::printf("seed %llu: %zu processes %.3f m, one process %.3f m (RMS 3D, mean over robots)\n",
                (unsigned long long)seed, robots.size(), multi, one);
    sum_multi += multi;
    sum_one += one;
    remove_on_success(f.dir);
  }
  const double multi = sum_multi / double(seeds.size()), one = sum_one / double(seeds.size());
  // The bound: within 20 % of the one-process realtime run, averaged over seeds.
  EXPECT_NEAR(multi, one, 0.2 * one) << "mean over " << seeds.size() << " seeds";
}

TEST(FleetProcesses, TwoProcessesTrackLikeOneProcess) { compare_with_one_process(kTwo, {"mav1", "mav2"}, 1); }

TEST(FleetProcesses, ThreeProcessesTrackLikeOneProcess) {
  compare_with_one_process(kThree, {"mav1", "mav2", "mav3"}, 2);
}

TEST(FleetProcesses, LaunchStartsEveryRobotAndStopsThemTogether) {
  const std::string dir = make_temp_dir("mcdt-dds-");
  const std::string domain = std::to_string(test_domain(7)), team = "lch" + std::to_string(getpid());
  // Runs to its end: every robot's process tracked and its bridges heard the teammate.
  std::vector<int> codes;
  ASSERT_TRUE(wait_all({spawn_mcdt({"launch", kTwo, "--duration", "5", "--start-delay", "1", "--log-dir", dir,
                                    "--dds-stats", dir, "--domain", domain, "--team", team},
                                   dir + "/launch.log")},
                       40, &codes));
  EXPECT_EQ(codes[0], 0) << read_file(dir + "/launch.log");
  for (std::uint32_t id : {1u, 2u}) {
    const std::string r = "mav" + std::to_string(id);
    EXPECT_EQ(tracking_rms_3d(read_file(dir + "/" + r + ".log")).count(id), 1u) << r;
    EXPECT_GT(json_number(dir + "/" + r + ".world_bus_out.json", "accepted").value_or(0), 0) << r;
  }
  // Stopped early (SIGTERM to the launcher): every robot stops, with its summary.
  Process launch = spawn_mcdt({"launch", kTwo, "--duration", "60", "--start-delay", "1", "--log-dir", dir,
                               "--domain", domain, "--team", team},
                              dir + "/launch2.log");
  std::this_thread::sleep_for(std::chrono::seconds(4));
  kill(launch.pid, SIGTERM);
  ASSERT_TRUE(wait_all({launch}, 15, &codes)) << "the launcher did not stop its robots";
  EXPECT_EQ(codes[0], 0) << read_file(dir + "/launch2.log");
  for (const char* r : {"mav1", "mav2"})
    EXPECT_NE(read_file(dir + "/" + r + ".log").find("realtime mode"), std::string::npos) << r << " did not stop cleanly";
  remove_on_success(dir);
}

TEST(FleetProcesses, RobotModeErrorsSayWhy) {
  const std::string dir = make_temp_dir("mcdt-dds-");
  struct Case {
    std::vector<std::string> args;
    int code;
    const char* message;
  };
  const Case cases[] = {
      {{"run", kTwo, "--robot", "mav7", "--duration", "1"}, 1, "no robot 'mav7' in the fleet (robots: mav1, mav2)"},
      {{"run", std::string(MCDT_SOURCE_DIR) + "/pipelines/demo.yaml", "--robot", "mav1"}, 1, "needs a fleet file"},
      {{"run", kTwo, "--robot", "mav1", "--mode", "deterministic", "--duration", "1"}, 1, "needs realtime mode"},
  };
  for (const Case& c : cases) {
    std::vector<int> codes;
    ASSERT_TRUE(wait_all({spawn_mcdt(c.args, dir + "/err.log")}, 30, &codes));
    EXPECT_EQ(codes[0], c.code) << c.message;
    EXPECT_NE(read_file(dir + "/err.log").find(c.message), std::string::npos) << read_file(dir + "/err.log");
  }
  remove_on_success(dir);
}

void sleep_until_unix(double t) {
  const double ahead = t - unix_now_s();
  if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
}

TEST(FleetProcesses, KilledRobotRestartsAndHearsTeammatesWithinTwoSeconds) {
  FleetRun f{{"mav1", "mav2"}, kTwo, "rst" + std::to_string(getpid()), make_temp_dir("mcdt-dds-"), test_domain(3), 1, 16};
  const std::string again = make_temp_dir("mcdt-dds-restart-");
  ASSERT_FALSE(f.dir.empty() || again.empty());
  const double epoch = unix_now_s() + kStartDelayS;
  Process mav1 = spawn_mcdt(robot_args(f, "mav1", epoch, 16), f.dir + "/mav1.log");
  Process mav2 = spawn_mcdt(robot_args(f, "mav2", epoch, 16), f.dir + "/mav2.log");
  sleep_until_unix(epoch + 5);
  kill_hard(mav2);  // SIGKILL: no goodbye on the wire
  sleep_until_unix(epoch + 6);
  FleetRun restarted = f;
  restarted.dir = again;
  const double restarted_at = unix_now_s();
  Process mav2b = spawn_mcdt(robot_args(restarted, "mav2", epoch, 8), again + "/mav2.log");
  std::vector<int> codes;
  ASSERT_TRUE(wait_all({mav1, mav2b}, 16 + kStartDelayS + 30, &codes)) << "a process ran past its bound";
  EXPECT_EQ(codes[0], 0) << read_file(f.dir + "/mav1.log");
  EXPECT_EQ(codes[1], 0) << read_file(again + "/mav2.log");

  const auto first = json_number(again + "/mav2.world_bus_out.json", "first_accept_unix_s");
  ASSERT_TRUE(first.has_value());
  ASSERT_GE(*first, 0.0) << "the restarted robot never received a teammate measurement";
  // From the restarted process's start (exec, plugin loading, discovery) to its first
  // teammate measurement.
  EXPECT_LT(*first - restarted_at, 2.0);
  std::printf("restarted mav2: first teammate measurement %.3f s after its process started\n", *first - restarted_at);
  // mav1 kept tracking throughout, on its own detections while mav2 was gone.
  const auto rms = tracking_rms_3d(read_file(f.dir + "/mav1.log"));
  ASSERT_EQ(rms.count(1), 1u);
  EXPECT_LT(rms.at(1), 1.5) << "mav1's track was lost";
  const auto samples = tracking_samples(read_file(f.dir + "/mav1.log")).at(1);
  const auto from_teammate = json_number(f.dir + "/mav1.world_bus_out.json", "accepted").value_or(0);
  EXPECT_GT(double(samples), from_teammate) << "mav1's tracker ran on teammates' measurements only";
  remove_on_success(f.dir);
  remove_on_success(again);
}

TEST(FleetProcesses, LossAndDelayOnTheDdsPathAreCountedAndTrackingContinues) {
  constexpr double kLoss = 0.3;
  FleetRun f{{"mav1", "mav2"}, kTwo, "flt" + std::to_string(getpid()), make_temp_dir("mcdt-dds-"), test_domain(6), 1, 12};
  f.extra = {"--dds-loss", "0.3", "--dds-latency-ms", "200"};
  std::vector<int> codes;
  ASSERT_TRUE(wait_all(start_robots(f, unix_now_s() + kStartDelayS), 12 + kStartDelayS + 30, &codes));
  for (std::size_t i = 0; i < f.robots.size(); ++i) {
    const std::string& r = f.robots[i];
    EXPECT_EQ(codes[i], 0) << r;
    const std::string stats = f.dir + "/" + r + ".world_bus_out.json";
    const double accepted = json_number(stats, "accepted").value_or(0);
    const double lost = json_number(stats, "lost_by_fault_model").value_or(-1);
    ASSERT_GT(accepted, 100) << r;
    // Binomial: the lost fraction is within 4 standard deviations of kLoss.
    const double sd = std::sqrt(kLoss * (1 - kLoss) / accepted);
    EXPECT_NEAR(lost / accepted, kLoss, 4 * sd) << r << ": " << lost << " of " << accepted << " lost";
    // Tracking continues: the robot scores a track all along (the tracker runs on every
    // own measurement) and it stays on the person; a lost track diverges by tens of metres.
    // Accuracy does suffer: 1.6 m RMS 3D here against ~1.0 m without faults (seed 1).
    const std::string log = read_file(f.dir + "/" + r + ".log");
    const auto rms = tracking_rms_3d(log);
    ASSERT_EQ(rms.size(), 1u) << r << " did not track";
    EXPECT_GT(tracking_samples(log).begin()->second, accepted - lost) << r;
    EXPECT_LT(rms.begin()->second, 3.0) << r;
  }
  remove_on_success(f.dir);
}

TEST(FleetProcesses, ClockOffsetIsBoundedAndReported) {
  // mav2's clock runs 200 ms ahead: its measurements reach mav1 stamped 200 ms late in
  // the scene, each off by at most person speed x offset.
  constexpr double kOffsetS = 0.2, kPersonSpeed = 1.0;  // pipelines/two_drones_moving.yaml
  FleetRun base{{"mav1", "mav2"}, kTwo, "clk0" + std::to_string(getpid()), make_temp_dir("mcdt-dds-"), test_domain(4), 1};
  FleetRun skew = base;
  skew.team = "clk1" + std::to_string(getpid());
  skew.dir = make_temp_dir("mcdt-dds-");
  skew.domain = test_domain(5);
  const double epoch = unix_now_s() + kStartDelayS;
  std::vector<Process> procs = start_robots(base, epoch);
  procs.push_back(spawn_mcdt(robot_args(skew, "mav1", epoch, kDurationS), skew.dir + "/mav1.log"));
  auto args2 = robot_args(skew, "mav2", epoch, kDurationS);
  args2.insert(args2.end(), {"--clock-offset-ms", std::to_string(kOffsetS * 1000)});
  procs.push_back(spawn_mcdt(args2, skew.dir + "/mav2.log"));
  ASSERT_TRUE(wait_all(procs, kDurationS + kStartDelayS + 30));

  // Reported: mav1 sees a median latency of about -200 ms and says so.
  const auto p50 = json_number(skew.dir + "/mav1.world_bus_out.json", "p50");
  ASSERT_TRUE(p50.has_value());
  EXPECT_NEAR(*p50, -kOffsetS * 1000, 20.0);
  EXPECT_NE(read_file(skew.dir + "/mav1.log").find("clocks and ours probably disagree"), std::string::npos);
  // Bounded: mav1 stays on the person. Its error would grow by about person speed x offset
  // (0.2 m) if runs were repeatable, but two realtime runs of one seed scatter by about 15 %
  // of the RMS each, with heavier tails on a loaded machine (docs/distributed.md), so one
  // pair cannot resolve 0.2 m; the check is that the track does not diverge (a lost track
  // is tens of metres off), as in the loss test, and the pair is printed.
  const double rms_base = tracking_rms_3d(read_file(base.dir + "/mav1.log")).at(1);
  const double rms_skew = tracking_rms_3d(read_file(skew.dir + "/mav1.log")).at(1);
  std::printf("mav1 RMS 3D: %.3f m without, %.3f m with mav2's clock %.0f ms ahead (person speed x offset %.2f m)\n",
              rms_base, rms_skew, kOffsetS * 1000, kPersonSpeed * kOffsetS);
  EXPECT_LT(rms_skew, 3.0);
  remove_on_success(base.dir);
  remove_on_success(skew.dir);
}

}  // namespace
}  // namespace mcdt::testing
