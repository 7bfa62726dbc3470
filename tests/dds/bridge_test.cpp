// The DDS bridge node across DDS participants in one process, on loopback only: stamps
// travel end to end, teams on one domain do not see each other, bad samples are counted
// and never passed on, the fault model acts on the DDS path. Each test has its own
// domain id and team names (parallel ctest runs do not cross-talk); every wait is bounded.

#include <unistd.h>

#include <chrono>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include <mcdt/testing/node_runner.hpp>

#include "dds_bridge_node.hpp"
#include "wire_clock.hpp"

namespace mcdt::transport::dds {
namespace {

using testing::NodeRunner;
using Clock = std::chrono::steady_clock;
constexpr auto kTimeout = std::chrono::seconds(10);

TimeNs steady_now() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

/// A domain id and a team suffix of this test process, `k` telling tests apart.
std::int64_t test_domain(int k) { return 1 + (static_cast<std::int64_t>(getpid()) * 7 + k) % 200; }
std::string team(const std::string& name) { return name + "-" + std::to_string(getpid()); }

NodeRunner open_bridge(std::uint32_t robot, std::map<std::string, ParamValue> params) {
  NodeRunner r = NodeRunner::create<DdsMeasurementBridge>();
  NodeContext c{"mav" + std::to_string(robot) + "/dds", "dds_world_measurements", robot, robot, false};
  params.emplace("reliability", std::string("reliable"));  // no loss to argue about on loopback
  params.emplace("history_depth", std::int64_t{64});        // a test's burst is kept whole
  Status st = r.open(params, c);
  EXPECT_TRUE(st.ok()) << st.message();
  return r;
}

const DdsMeasurementBridge& bridge(NodeRunner& r) { return r.node<DdsMeasurementBridge>(); }

/// Ticks the receivers until `done` or the timeout; returns `done()`.
bool tick_until(std::vector<NodeRunner*> receivers, const std::function<bool()>& done) {
  const auto end = Clock::now() + kTimeout;
  while (!done() && Clock::now() < end) {
    for (auto* r : receivers) EXPECT_TRUE(r->process(true).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

WorldMeasurements one_measurement(std::uint32_t robot) {
  WorldMeasurements m;
  m.robot_id = robot;
  WorldMeasurement w;
  w.z = {1, 2, 0.85};
  w.covariance = Eigen::Matrix3d::Identity() * 0.3;
  m.measurements.push_back(w);
  return m;
}

void publish(NodeRunner& r, std::uint32_t robot, std::uint64_t seq, TimeNs capture) {
  r.set_input("in", one_measurement(robot), Stamp{capture, seq, robot});
  ASSERT_TRUE(r.process().ok());
}

TEST(DdsBridge, StampsTravelAndTeamsOnOneDomainDoNotSeeEachOther) {
  const auto d = test_domain(1);
  NodeRunner a1 = open_bridge(1, {{"domain_id", d}, {"team", team("a")}});
  NodeRunner a2 = open_bridge(2, {{"domain_id", d}, {"team", team("a")}});
  NodeRunner b1 = open_bridge(1, {{"domain_id", d}, {"team", team("b")}});
  NodeRunner b2 = open_bridge(2, {{"domain_id", d}, {"team", team("b")}});
  ASSERT_TRUE(tick_until({&a2, &b2}, [&] { return bridge(a2).matched_writers() >= 1 && bridge(b2).matched_writers() >= 1; }))
      << "discovery on loopback did not complete";
  const TimeNs t0 = steady_now() - from_millis(100);
  for (std::uint64_t i = 0; i < 20; ++i) publish(a1, 1, 100 + i, t0 + from_millis(static_cast<double>(i)));
  for (std::uint64_t i = 0; i < 7; ++i) publish(b1, 1, 900 + i, t0);
  ASSERT_TRUE(tick_until({&a2, &b2}, [&] { return a2.outputs("out").size() >= 20 && b2.outputs("out").size() >= 7; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(a2.process(true).ok());
  ASSERT_TRUE(b2.process(true).ok());
  const auto& got = a2.outputs("out");
  ASSERT_EQ(got.size(), 20u) << "team a received team b's samples";
  EXPECT_EQ(b2.outputs("out").size(), 7u) << "team b received team a's samples";
  EXPECT_EQ(bridge(a2).matched_writers(), 1) << "a team's reader matched another team's writer";
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].stamp().sequence, 100 + i);
    EXPECT_EQ(got[i].stamp().robot_id, 1u);
    // Out through the system clock and back: the capture time is kept to well under 1 ms.
    EXPECT_NEAR(static_cast<double>(got[i].stamp().capture_time - (t0 + from_millis(double(i)))), 0.0, 1e6);
    ASSERT_NE(got[i].get<WorldMeasurements>(), nullptr);
    EXPECT_EQ(got[i].get<WorldMeasurements>()->measurements.at(0).z, Eigen::Vector3d(1, 2, 0.85));
  }
  EXPECT_EQ(bridge(a1).stats().published, 20u);
  EXPECT_EQ(bridge(a2).stats().rejected_total(), 0u);
}

TEST(DdsBridge, BadSamplesAreCountedAndNeverPassedOn) {
  const auto d = test_domain(2);
  NodeRunner rx = open_bridge(2, {{"domain_id", d}, {"team", team("t")}, {"robot_ids", std::vector<double>{1, 2, 3}}});
  EndpointOptions o;
  o.domain_id = static_cast<std::uint32_t>(d);
  o.team = team("t");
  o.topic = "mcdt_world_measurements";
  o.reliable = true;
  o.history_depth = 64;
  auto raw = Endpoint::open(&mcdt_wire_WorldMeasurements_desc, o);
  ASSERT_TRUE(raw.ok()) << raw.status().message();
  ASSERT_TRUE(tick_until({&rx}, [&] { return bridge(rx).matched_writers() >= 1; }));

  const std::int64_t now = unix_now_ns();
  auto write = [&](WorldMeasurements m, std::uint32_t sender, const std::function<void(EncodedMeasurements&)>& spoil,
                   const std::string& in_team) {
    auto e = encode_measurements(m, Stamp{now, 1, sender}, now, in_team);
    spoil(*e);
    ASSERT_TRUE((*raw)->write(&e->sample).ok());
  };
  auto keep = [](EncodedMeasurements&) {};
  const std::string t = team("t");
  write(one_measurement(1), 1, keep, t);                                                    // good
  write(one_measurement(1), 1, [](EncodedMeasurements& e) { e.sample.version = 99; }, t);  // wrong version
  write(one_measurement(9), 9, keep, t);                                                    // unknown robot
  write(one_measurement(2), 2, keep, t);                                                    // claims our own id
  WorldMeasurements big = one_measurement(3);
  big.measurements.resize(40, big.measurements[0]);
  write(big, 3, keep, t);                                                                        // oversized
  write(one_measurement(3), 3, [](EncodedMeasurements& e) { e.items[0].z[2] = std::nan(""); }, t);  // malformed
  // Another team's sample, as a writer in partition "*" would deliver it.
  EndpointOptions wild = o;
  wild.team = "*";
  auto everywhere = Endpoint::open(&mcdt_wire_WorldMeasurements_desc, wild);
  ASSERT_TRUE(everywhere.ok()) << everywhere.status().message();
  ASSERT_TRUE(tick_until({&rx}, [&] { return bridge(rx).matched_writers() >= 2; }));
  auto other = encode_measurements(one_measurement(1), Stamp{now, 2, 1}, now, team("other"));
  ASSERT_TRUE((*everywhere)->write(&other->sample).ok());

  const BridgeStats& s = bridge(rx).stats();
  ASSERT_TRUE(tick_until({&rx}, [&] { return s.accepted + s.rejected_total() >= 7; }));
  EXPECT_EQ(s.accepted, 1u);
  EXPECT_EQ(rx.outputs("out").size(), 1u);
  EXPECT_EQ(rx.outputs("out").at(0).stamp().robot_id, 1u);
  EXPECT_EQ(s.rejected[size_t(RejectReason::kWrongVersion)], 1u);
  EXPECT_EQ(s.rejected[size_t(RejectReason::kUnknownRobot)], 2u);
  EXPECT_EQ(s.rejected[size_t(RejectReason::kOversized)], 1u);
  EXPECT_EQ(s.rejected[size_t(RejectReason::kMalformed)], 1u);
  EXPECT_EQ(s.rejected[size_t(RejectReason::kOtherTeam)], 1u);
  EXPECT_NE(s.json().find("\"unknown_robot\": 2"), std::string::npos) << s.json();
}

TEST(DdsBridge, FaultModelActsOnTheDdsPath) {
  const auto d = test_domain(3);
  NodeRunner tx = open_bridge(1, {{"domain_id", d}, {"team", team("f")}});
  NodeRunner lossy = open_bridge(2, {{"domain_id", d}, {"team", team("f")}, {"loss", 1.0}});
  NodeRunner slow = open_bridge(3, {{"domain_id", d}, {"team", team("f")}, {"latency_ms", 200.0}});
  ASSERT_TRUE(tick_until({&lossy, &slow}, [&] {
    return bridge(lossy).matched_writers() >= 1 && bridge(slow).matched_writers() >= 1;
  }));
  for (std::uint64_t i = 0; i < 10; ++i) publish(tx, 1, i, steady_now());
  ASSERT_TRUE(tick_until({&lossy, &slow}, [&] {
    return bridge(lossy).stats().accepted >= 10 && bridge(slow).stats().accepted >= 10;
  }));
  EXPECT_EQ(bridge(lossy).stats().lost_by_fault_model, 10u);
  EXPECT_TRUE(lossy.outputs("out").empty());
  const auto& delays = slow.emit_delays("out");
  ASSERT_EQ(delays.size(), 10u);
  for (TimeNs t : delays) EXPECT_EQ(t, from_millis(200));
}

TEST(DdsBridge, RefusesDeterministicMode) {
  NodeRunner r = NodeRunner::create<DdsMeasurementBridge>();
  NodeContext c{"mav1/dds", "dds_world_measurements", 1, 1, true};
  Status st = r.open({{"domain_id", test_domain(4)}}, c);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("realtime"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace mcdt::transport::dds
