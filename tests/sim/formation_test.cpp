// The formation behaviour: goal at distance and altitude, facing the person, hover on an
// untrustworthy track, repulsion from close teammates.

#include <cmath>

#include <gtest/gtest.h>

#include <mcdt/messages/command.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "formation_node.hpp"

namespace {

using mcdt::testing::NodeRunner;

mcdt::Track track_at(const Eigen::Vector3d& p, double var) {
  mcdt::Track t;
  t.initialized = true;
  t.state.head<3>() = p;
  t.covariance = Eigen::Matrix<double, 6, 6>::Identity() * var;
  return t;
}

mcdt::PoseWithCovariance pose_at(const Eigen::Vector3d& p, double yaw) {
  mcdt::PoseWithCovariance pose;
  pose.pose.position = p;
  pose.pose.rpy = {0, 0, yaw};
  return pose;
}

NodeRunner open_controller(std::uint32_t robot_id = 1) {
  auto r = NodeRunner::create<mcdt::control::FormationNode>();
  mcdt::NodeContext ctx;
  ctx.robot_id = robot_id;
  const auto st = r.open({{"gain", 0.5}, {"max_speed", 30.0}, {"max_yaw_rate", 10.0}}, ctx);
  EXPECT_TRUE(st.ok()) << st.to_string();
  return r;
}

TEST(Formation, StepsTowardDistanceAndAltitudeAndFacesThePerson) {
  auto r = open_controller(4);
  r.set_input("pose", pose_at({-12, 0, 6}, 0.3));
  r.set_input("track", track_at({0, 0, 0.85}, 0.1), mcdt::Stamp{100, 5, 2});
  ASSERT_TRUE(r.process().ok());
  const auto* cmd = r.last<mcdt::ControlCommand>("command");
  ASSERT_NE(cmd, nullptr);
  // Goal (-8, 0, 8): error (4, 0, 2), times the gain 0.5.
  EXPECT_NEAR(cmd->velocity.x(), 2.0, 1e-12);
  EXPECT_NEAR(cmd->velocity.y(), 0.0, 1e-12);
  EXPECT_NEAR(cmd->velocity.z(), 1.0, 1e-12);
  EXPECT_NEAR(cmd->yaw_rate, 1.5 * (0.0 - 0.3), 1e-12);  // the person is due east
  EXPECT_EQ(r.outputs("command").back().stamp().robot_id, 4u);  // routed by own id
}

TEST(Formation, HoversOnAnUntrustworthyTrack) {
  auto r = open_controller();
  r.set_input("pose", pose_at({-12, 0, 6}, 0.0));
  r.set_input("track", track_at({0, 0, 0.85}, 50.0));  // 10 m horizontal stddev
  ASSERT_TRUE(r.process().ok());
  const auto* cmd = r.last<mcdt::ControlCommand>("command");
  EXPECT_EQ(cmd->velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(cmd->yaw_rate, 0.0);
}

TEST(Formation, CloseTeammatesRepel) {
  auto r = open_controller(1);
  r.set_input("pose", pose_at({-8, 0, 8}, 0.0));  // already at the goal
  r.set_input("teammates", pose_at({-8, 1, 8}, 0.0), mcdt::Stamp{0, 0, 2});
  r.set_input("track", track_at({0, 0, 0.85}, 0.1));
  ASSERT_TRUE(r.process().ok());
  const auto* cmd = r.last<mcdt::ControlCommand>("command");
  EXPECT_LT(cmd->velocity.y(), -1.0);  // pushed away (south), saturated at 1.5 m/s
  EXPECT_NEAR(cmd->velocity.norm(), 1.5, 1e-9);
}

TEST(Formation, RejectsNonFiniteInput) {
  auto r = open_controller();
  r.set_input("pose", pose_at({NAN, 0, 8}, 0.0));
  r.set_input("track", track_at({0, 0, 0.85}, 0.1));
  auto st = r.process();
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("non-finite"), std::string::npos);
}

}  // namespace
