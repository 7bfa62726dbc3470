// The formation_mpc node alone (NodeRunner): goal, yaw, bounds, holding on an untrusted
// track, bad and stale inputs counted, teammates repelled and spread, parameters checked.

#include <cmath>

#include <gtest/gtest.h>

#include <mcdt/messages/command.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "formation_mpc_node.hpp"

namespace {

using mcdt::from_seconds;
using mcdt::testing::NodeRunner;
using Node = mcdt::control::FormationMpcNode;

mcdt::Track track_at(const Eigen::Vector3d& p, double var, const Eigen::Vector3d& v = Eigen::Vector3d::Zero(),
                     double t = 0.0) {
  mcdt::Track tr;
  tr.initialized = true;
  tr.state << p, v;
  tr.covariance = Eigen::Matrix<double, 6, 6>::Identity() * var;
  tr.time = tr.last_update = from_seconds(t);
  return tr;
}

mcdt::PoseWithCovariance pose_at(const Eigen::Vector3d& p, double yaw) {
  mcdt::PoseWithCovariance pose;
  pose.pose.position = p;
  pose.pose.rpy = {0, 0, yaw};
  return pose;
}

NodeRunner open_controller(std::uint32_t robot_id = 1, std::map<std::string, mcdt::ParamValue> params = {}) {
  auto r = NodeRunner::create<Node>();
  mcdt::NodeContext ctx;
  ctx.robot_id = robot_id;
  const auto st = r.open(params, ctx);
  EXPECT_TRUE(st.ok()) << st.to_string();
  return r;
}

const mcdt::ControlCommand& run(NodeRunner& r, const mcdt::Track& track, double t) {
  r.set_now(from_seconds(t));
  r.set_input("track", track, mcdt::Stamp{from_seconds(t), 1, 9});
  const auto st = r.process();
  EXPECT_TRUE(st.ok()) << st.to_string();
  const auto* cmd = r.last<mcdt::ControlCommand>("command");
  if (!cmd) throw std::runtime_error("no command");
  return *cmd;
}

TEST(FormationMpcNode, StepsTowardTheGoalWithinBoundsAndFacesThePerson) {
  auto r = open_controller(4);
  r.set_input("pose", pose_at({-12, 0, 6}, 0.3));
  const auto& cmd = run(r, track_at({0, 0, 0.85}, 0.1), 0.0);
  // Goal (-8, 0, 8): east and up. From rest one step of at most 5 and 2 m/s^2.
  EXPECT_NEAR(cmd.velocity.x(), 0.5, 1e-6);  // the acceleration bound is active
  EXPECT_NEAR(cmd.velocity.y(), 0.0, 1e-9);
  EXPECT_GT(cmd.velocity.z(), 0.0);
  EXPECT_LE(cmd.velocity.z(), 0.2 + 1e-9);
  EXPECT_NEAR(cmd.yaw_rate, 1.5 * (0.0 - 0.3), 1e-9);  // the person is due east
  EXPECT_EQ(r.outputs("command").back().stamp().robot_id, 4u);
  EXPECT_EQ(r.node<Node>().counters().followed, 1u);
  // Later cycles accelerate further, never past the velocity limits.
  for (int k = 1; k < 40; ++k) {
    const auto& c = run(r, track_at({0, 0, 0.85}, 0.1, {}, 0.1 * k), 0.1 * k);
    EXPECT_LE(std::abs(c.velocity.x()), 3.0 + 1e-12);
    EXPECT_LE(std::abs(c.velocity.z()), 2.0 + 1e-12);
  }
}

TEST(FormationMpcNode, FeedsTheTrackVelocityForward) {
  auto r = open_controller();
  r.set_input("pose", pose_at({-8, 0, 8}, 0.0));  // at the goal, person walks east
  const auto& cmd = run(r, track_at({0, 0, 0.85}, 0.1, {1.5, 0, 0}), 0.0);
  EXPECT_GT(cmd.velocity.x(), 0.4);  // starts to move with the person at once
}

TEST(FormationMpcNode, HoldsPositionOnAnUntrustedTrackAndCountsWhy) {
  auto r = open_controller();
  r.set_input("pose", pose_at({-12, 0, 6}, 0.0));
  auto cmd = run(r, track_at({0, 0, 0.85}, 50.0), 0.0);  // 10 m horizontal stddev
  EXPECT_LE(cmd.velocity.norm(), 1e-9);
  EXPECT_EQ(cmd.yaw_rate, 0.0);
  mcdt::Track uninit = track_at({0, 0, 0.85}, 0.1);
  uninit.initialized = false;
  run(r, uninit, 0.1);
  run(r, track_at({0, 0, 0.85}, 0.1, {}, -10.0), 0.2);  // last update 10.2 s ago
  mcdt::Track nan_track = track_at({NAN, 0, 0.85}, 0.1);
  cmd = run(r, nan_track, 0.3);
  EXPECT_TRUE(cmd.velocity.allFinite());
  EXPECT_LE(cmd.velocity.norm(), 1e-9);
  const auto& c = r.node<Node>().counters();
  EXPECT_EQ(c.held, 4u);
  EXPECT_EQ(c.uncertain_tracks, 1u);
  EXPECT_EQ(c.uninitialized_tracks, 1u);
  EXPECT_EQ(c.stale_tracks, 1u);
  EXPECT_EQ(c.non_finite_tracks, 1u);
  EXPECT_EQ(c.followed, 0u);
}

TEST(FormationMpcNode, BrakesToTheHoldPointWhenTheTrackBecomesUntrusted) {
  auto r = open_controller();
  r.set_input("pose", pose_at({-12, 0, 8}, 0.0));
  for (int k = 0; k < 10; ++k) run(r, track_at({0, 0, 0.85}, 0.1, {}, 0.1 * k), 0.1 * k);  // speeding east
  const double vx = r.last<mcdt::ControlCommand>("command")->velocity.x();
  ASSERT_GT(vx, 1.0);
  const auto& held = run(r, track_at({0, 0, 0.85}, 50.0, {}, 1.0), 1.0);
  EXPECT_LT(held.velocity.x(), vx);  // slows down (at most 0.5 m/s per step), not a jump to 0
  EXPECT_GE(held.velocity.x(), vx - 0.5 - 1e-9);
}

TEST(FormationMpcNode, NonFinitePoseHoversAndIsCounted) {
  auto r = open_controller();
  r.set_input("pose", pose_at({NAN, 0, 8}, 0.0));
  const auto& cmd = run(r, track_at({0, 0, 0.85}, 0.1), 0.0);
  EXPECT_EQ(cmd.velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.node<Node>().counters().non_finite_poses, 1u);
}

TEST(FormationMpcNode, CloseTeammatesRepelUntilTheirPoseGoesStale) {
  auto r = open_controller(1);
  r.set_input("pose", pose_at({-8, 0, 8}, 0.0));  // at the goal
  r.set_input("teammates", pose_at({-8, 1, 8}, 0.0), mcdt::Stamp{0, 0, 2});
  const double vy = run(r, track_at({0, 0, 0.85}, 0.1), 0.0).velocity.y();
  EXPECT_LT(vy, -1.0);  // pushed south, the 1.5 m/s saturated repulsion plus the plan
  r.clear_input("teammates");
  double later = 0;  // from 3 s on (> the 1 s timeout) the MPC brakes the drift, nothing pushes
  for (int k = 0; k < 10; ++k) later = run(r, track_at({0, 0, 0.85}, 0.1, {}, 3.0 + 0.1 * k), 3.0 + 0.1 * k).velocity.y();
  EXPECT_EQ(r.node<Node>().counters().stale_teammates, 1u);
  EXPECT_GT(later, -0.2);  // the repulsion is gone
}

TEST(FormationMpcNode, RejectsTeammatePosesThatAreNaNOrCarryItsOwnId) {
  auto r = open_controller(1);
  r.set_input("pose", pose_at({-8, 0, 8}, 0.0));
  r.set_input("teammates", pose_at({NAN, 1, 8}, 0.0), mcdt::Stamp{0, 0, 2});
  run(r, track_at({0, 0, 0.85}, 0.1), 0.0);
  r.set_input("teammates", pose_at({-8, 1, 8}, 0.0), mcdt::Stamp{0, 0, 1});
  const auto& cmd = run(r, track_at({0, 0, 0.85}, 0.1), 0.0);
  EXPECT_EQ(r.node<Node>().counters().rejected_teammate_poses, 2u);
  EXPECT_LE(cmd.velocity.norm(), 1e-6);  // neither repelled
}

TEST(FormationMpcNode, SpreadsAwayFromATeammateAtACloseBearing) {
  // Self at bearing 20 deg, the teammate at -20 deg (5.5 m apart, beyond the repulsion):
  // 40 < 90 deg, so self turns counter-clockwise (tangent (-sin 20, cos 20)).
  const double b = 20 * M_PI / 180;
  auto r = open_controller(1);
  r.set_input("pose", pose_at({8 * std::cos(b), 8 * std::sin(b), 8}, b + M_PI));
  r.set_input("teammates", pose_at({8 * std::cos(b), -8 * std::sin(b), 8}, 0.0), mcdt::Stamp{0, 0, 2});
  const auto& cmd = run(r, track_at({0, 0, 0.85}, 0.1), 0.0);
  EXPECT_GT(cmd.velocity.dot(Eigen::Vector3d(-std::sin(b), std::cos(b), 0)), 0.1);
  // With spread_gain 0 it stays put.
  auto still = open_controller(1, {{"spread_gain", 0.0}});
  still.set_input("pose", pose_at({8 * std::cos(b), 8 * std::sin(b), 8}, b + M_PI));
  still.set_input("teammates", pose_at({8 * std::cos(b), -8 * std::sin(b), 8}, 0.0), mcdt::Stamp{0, 0, 2});
  EXPECT_LE(run(still, track_at({0, 0, 0.85}, 0.1), 0.0).velocity.norm(), 1e-6);
}

TEST(FormationMpcNode, RefusesBadParametersWithClearErrors) {
  auto r = NodeRunner::create<Node>();
  auto st = r.open({{"separation_deg", 120.0}});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("exceeds max_separation_deg"), std::string::npos) << st.message();
  auto r2 = NodeRunner::create<Node>();
  st = r2.open({{"max_acceleration", std::vector<double>{5.0, -5.0, 2.0}}});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("max_acceleration"), std::string::npos) << st.message();
  auto r3 = NodeRunner::create<Node>();
  st = r3.open({{"steps", std::int64_t{0}}});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("steps"), std::string::npos) << st.message();
}

}  // namespace
