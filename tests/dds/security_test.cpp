// DDS Security on a team (scripts/make_dds_security.sh): authenticated, access-controlled,
// encrypted. A participant without a valid identity, either none at all or one from
// another CA, can neither read the team's topic nor inject into it. Loopback only; own
// domain id and team; bounded waits.

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include <mcdt/testing/node_runner.hpp>

#include "dds_bridge_node.hpp"

namespace mcdt::transport::dds {
namespace {

using testing::NodeRunner;
using Clock = std::chrono::steady_clock;

std::string make_identities(const std::string& name, const std::string& ids) {
  const std::string dir = std::filesystem::temp_directory_path().string() + "/mcdt-sec-" + name + "-" +
                          std::to_string(getpid());
  const std::string cmd = "bash " + std::string(MCDT_SOURCE_DIR) + "/scripts/make_dds_security.sh " + dir + " " + ids +
                          " > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return dir;
}

NodeRunner open_bridge(std::uint32_t robot, std::int64_t domain, const std::string& team, const std::string& security) {
  NodeRunner r = NodeRunner::create<DdsMeasurementBridge>();
  NodeContext c{"mav" + std::to_string(robot) + "/dds", "dds_world_measurements", robot, robot, false};
  Status st = r.open({{"domain_id", domain},
                      {"team", team},
                      {"security", security},
                      {"reliability", std::string("reliable")},
                      {"history_depth", std::int64_t{64}}},
                     c);
  EXPECT_TRUE(st.ok()) << st.message();
  return r;
}

const DdsMeasurementBridge& bridge(NodeRunner& r) { return r.node<DdsMeasurementBridge>(); }

void publish(NodeRunner& r, std::uint32_t robot, std::uint64_t seq) {
  WorldMeasurements m;
  m.robot_id = robot;
  m.measurements.push_back(WorldMeasurement{});
  const TimeNs now = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  r.set_input("in", m, Stamp{now, seq, robot});
  ASSERT_TRUE(r.process().ok());
}

std::size_t from_robot(const NodeRunner& r, std::uint32_t robot) {
  std::size_t n = 0;
  for (const auto& p : r.outputs("out")) n += p.stamp().robot_id == robot;
  return n;
}

/// An intruder (identity dir `security`, empty: none): publishes as robot 3 and listens
/// for 4.5 s; writes "received N matched M" to `report`. Returns the child's exit code.
int run_intruder(std::int64_t domain, const std::string& team, const std::string& security, const std::string& report) {
  NodeRunner plain = NodeRunner::create<DdsMeasurementBridge>();
  NodeContext c{"mav3/dds", "dds_world_measurements", 3, 3, false};
  if (!plain.open({{"domain_id", domain}, {"team", team}, {"security", security}, {"reliability", std::string("reliable")}}, c).ok())
    return 2;
  const auto end = Clock::now() + std::chrono::milliseconds(4500);
  for (std::uint64_t seq = 0; Clock::now() < end; ++seq) {
    publish(plain, 3, seq);
    if (!plain.process(true).ok()) return 3;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::ofstream(report) << "received " << plain.outputs("out").size() << " matched " << bridge(plain).matched_writers();
  plain.close();
  return 0;
}

std::string read_report(const std::string& path) {
  std::ifstream f(path);
  std::string s;
  std::getline(f, s);
  return s;
}

/// What a team of robots 1 and 2 (identities in `team_dir`, empty: unsecured) received
/// while intruders (one process each, identity dirs `intruders`) published as robot 3,
/// and what each intruder read ("received N matched M").
struct Outcome {
  std::size_t sent = 0, from_teammate = 0, from_intruders = 0;
  int matched = 0;
  std::vector<std::string> intruder_reports;
};

Outcome run_team_with_intruders(const std::string& team_dir, const std::vector<std::string>& intruders, int k,
                                const std::string& report_dir) {
  const std::int64_t domain = 1 + (static_cast<std::int64_t>(getpid()) * 7 + 57 + k) % 200;
  const std::string team = "sec-" + std::to_string(getpid()) + "-" + std::to_string(k);
  // Each intruder is its own process, as an attacker is (forked before this process
  // creates its DDS entities; each reports what it read in a file): Cyclone DDS does not
  // mix secured and unsecured participants of one domain in one process, and matches
  // participants of one process locally, without the authentication handshake.
  std::vector<pid_t> children;
  for (std::size_t i = 0; i < intruders.size(); ++i) {
    const pid_t child = fork();
    if (child == 0) _exit(run_intruder(domain, team, intruders[i], report_dir + "/intruder" + std::to_string(i)));
    children.push_back(child);
  }
  NodeRunner a1 = open_bridge(1, domain, team, team_dir);
  NodeRunner a2 = open_bridge(2, domain, team, team_dir);
  // 4 s of traffic: authentication completes in well under a second on loopback, so a
  // participant that could get in would have by then.
  Outcome out;
  const auto end = Clock::now() + std::chrono::seconds(4);
  while (Clock::now() < end) {
    publish(a1, 1, out.sent++);
    EXPECT_TRUE(a1.process(true).ok());
    EXPECT_TRUE(a2.process(true).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  out.from_teammate = from_robot(a2, 1);
  out.from_intruders = from_robot(a2, 3);
  out.matched = bridge(a2).matched_writers();
  for (std::size_t i = 0; i < children.size(); ++i) {
    int status = -1;
    const bool ok = children[i] > 0 && waitpid(children[i], &status, 0) == children[i] && WIFEXITED(status) &&
                    WEXITSTATUS(status) == 0;
    out.intruder_reports.push_back(ok ? read_report(report_dir + "/intruder" + std::to_string(i)) : "failed");
  }
  return out;
}

TEST(DdsSecurity, WithoutSecurityAnOutsiderReadsAndInjects) {
  // The control for the test below: the same harness does see an outsider get in.
  const std::string dir = std::filesystem::temp_directory_path().string() + "/mcdt-sec-ctl-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const Outcome o = run_team_with_intruders("", {""}, 0, dir);
  EXPECT_GT(o.from_teammate, o.sent / 2);
  EXPECT_GT(o.from_intruders, 0u);
  ASSERT_EQ(o.intruder_reports.size(), 1u);
  EXPECT_NE(o.intruder_reports[0].rfind("received 0", 0), 0u) << o.intruder_reports[0];
  std::filesystem::remove_all(dir);
}

TEST(DdsSecurity, OnlyTheTeamsIdentitiesReadAndWrite) {
  const std::string team_dir = make_identities("team", "1 2");
  const std::string rogue_dir = make_identities("rogue", "3");  // a valid identity of another CA
  const Outcome o = run_team_with_intruders(team_dir, {"", rogue_dir}, 1, team_dir);
  EXPECT_GT(o.from_teammate, o.sent / 2) << "the team's own members did not talk";
  EXPECT_EQ(o.from_intruders, 0u) << "an outsider injected into the team";
  EXPECT_EQ(o.matched, 1) << "a2 matched an outsider's writer";
  ASSERT_EQ(o.intruder_reports.size(), 2u);
  EXPECT_EQ(o.intruder_reports[0], "received 0 matched 0") << "a participant without identity read the team";
  EXPECT_EQ(o.intruder_reports[1], "received 0 matched 0") << "a participant of another CA read the team";
  std::filesystem::remove_all(team_dir);
  std::filesystem::remove_all(rogue_dir);
}

TEST(DdsSecurity, MissingFilesAreAClearError) {
  NodeRunner r = NodeRunner::create<DdsMeasurementBridge>();
  NodeContext c{"mav9/dds", "dds_world_measurements", 9, 9, false};
  Status st = r.open({{"domain_id", std::int64_t{3}}, {"security", std::string("/nonexistent")}}, c);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("/nonexistent/ca_cert.pem is missing"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace mcdt::transport::dds
