// The simulated world: its boxes are the projections of the person (so the measurement
// model inverts them exactly), the paths are what the scenario says, commands fly.

#include <chrono>
#include <cmath>

#include <gtest/gtest.h>

#include <mcdt/eval/metrics.hpp>
#include <mcdt/geometry/box_measurement.hpp>
#include <mcdt/geometry/pinhole.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "sim_world_node.hpp"

namespace {

using mcdt::testing::NodeRunner;

NodeRunner open_world(std::map<std::string, mcdt::ParamValue> params, std::uint64_t seed = 7) {
  auto r = NodeRunner::create<mcdt::sim::SimWorldNode>();
  mcdt::NodeContext ctx;
  ctx.node_name = "world/sim";
  ctx.seed = seed;
  auto st = r.open(params, ctx);
  EXPECT_TRUE(st.ok()) << st.to_string();
  return r;
}

void tick(NodeRunner& r, double t) {
  r.set_now(mcdt::from_seconds(t));
  auto st = r.process(/*tick=*/true);
  ASSERT_TRUE(st.ok()) << st.to_string();
}

TEST(SimWorld, PublishesPerRobotPacketsAndCameraOnce) {
  auto r = open_world({{"robot_ids", std::vector<double>{3, 5, 9}}});
  tick(r, 0.0);
  tick(r, 0.025);
  EXPECT_EQ(r.outputs("camera").size(), 3u);
  EXPECT_EQ(r.outputs("pose").size(), 6u);
  EXPECT_EQ(r.outputs("view").size(), 6u);
  EXPECT_EQ(r.outputs("truth").size(), 2u);
  EXPECT_EQ(r.outputs("view")[0].stamp().robot_id, 3u);
  EXPECT_EQ(r.outputs("view")[1].stamp().robot_id, 5u);
  EXPECT_EQ(r.outputs("view")[2].stamp().robot_id, 9u);
  EXPECT_EQ(r.outputs("view")[3].stamp().capture_time, mcdt::from_seconds(0.025));
}

TEST(SimWorld, TrueBoxInvertsExactlyThroughTheMeasurementModel) {
  // Person seen by two drones, moving: the box edges are projections of head and feet,
  // so the noiseless solve of the measurement model returns the true centroid.
  auto r = open_world({{"scenario", std::string("random_walk")}, {"person_height_std", 0.0}});
  for (int k = 0; k < 200; ++k) tick(r, 0.025 * k);
  const auto& views = r.outputs("view");
  const auto* cam = r.outputs("camera").front().get<mcdt::CameraInfo>();
  ASSERT_NE(cam, nullptr);
  int checked = 0;
  for (const auto& p : views) {
    const auto* v = p.get<mcdt::SimulatedView>();
    ASSERT_NE(v, nullptr);
    if (!v->person_in_front) continue;
    // Top and bottom are exactly the projections of head and feet.
    const Eigen::Vector3d half(0, 0, 1.69 / 2);
    auto head = mcdt::geometry::project_world_point(cam->intrinsics, v->true_pose, cam->mount, v->person_position + half);
    auto feet = mcdt::geometry::project_world_point(cam->intrinsics, v->true_pose, cam->mount, v->person_position - half);
    ASSERT_TRUE(head.ok() && feet.ok());
    EXPECT_NEAR(v->person_box.top, head->pixel.y(), 1e-9);
    EXPECT_NEAR(v->person_box.bottom, feet->pixel.y(), 1e-9);
    // The measurement model puts the centroid on the box's centre column; under
    // perspective the segment's projection is slanted and the centre column is the mean
    // of head and feet columns, so the noiseless solve is off by millimetres to a
    // centimetre here (second order in the off-axis angle); a frame or sign error would
    // be off by metres.
    auto c = mcdt::geometry::solve_person_centroid(v->person_box, 1.69, cam->intrinsics, v->true_pose, cam->mount);
    ASSERT_TRUE(c.ok()) << c.status().to_string();
    EXPECT_LT((*c - v->person_position).norm(), 0.02);
    EXPECT_NEAR(v->person_position.z(), 1.69 / 2, 1e-12);
    ++checked;
  }
  EXPECT_EQ(checked, 400);  // in view of both drones on every frame
}

TEST(SimWorld, StartsWithThePersonNearTheImageCentre) {
  auto r = open_world({});
  tick(r, 0.0);
  const auto* v = r.outputs("view").front().get<mcdt::SimulatedView>();
  ASSERT_TRUE(v->person_in_front);
  EXPECT_NEAR(v->person_box.center_u(), 1020.5, 1.0);  // yawed at the person
  // 8 m away and 8 m up, a 45-degree camera: the person is well inside the image.
  EXPECT_GT(v->person_box.top, 0);
  EXPECT_LT(v->person_box.bottom, 1086);
  EXPECT_GT(v->person_box.height(), 80);
}

TEST(SimWorld, SquareScenarioWalksTheNorthAlignedOutline) {
  auto r = open_world({{"scenario", std::string("square")}, {"person_speed", 1.0}, {"square_side", 3.0}});
  mcdt::eval::Square sq{{1.5, 1.5}, 0.0, 3.0};  // starts at the south-west corner (0, 0)
  double max_off = 0;
  for (int k = 0; k <= 480; ++k) {  // 12 s = one lap
    tick(r, 0.025 * k);
    const auto* g = r.outputs("truth").back().get<mcdt::GroundTruth>();
    Eigen::Vector3d p = g->person_position;
    p.z() = 0;
    max_off = std::max(max_off, (p - sq.closest_point(p)).norm());
  }
  EXPECT_LT(max_off, 1e-9);
  const auto* g = r.outputs("truth").back().get<mcdt::GroundTruth>();
  EXPECT_LT(g->person_position.head<2>().norm(), 1e-6);  // back at the start after a lap
}

TEST(SimWorld, CommandsMoveTheRobotWithTheFirstOrderLag) {
  auto r = open_world({{"robot_ids", std::vector<double>{1}}, {"velocity_time_constant", 0.5}});
  tick(r, 0.0);
  const auto x0 = r.outputs("truth").back().get<mcdt::GroundTruth>()->robots[0].true_pose.position;
  mcdt::ControlCommand cmd;
  cmd.velocity = {1.0, 0.0, 0.0};
  r.set_trigger("commands");
  r.set_input("commands", cmd, mcdt::Stamp{0, 0, 1});
  ASSERT_TRUE(r.process().ok());
  for (int k = 1; k <= 400; ++k) tick(r, 0.025 * k);  // 10 s
  const auto x1 = r.outputs("truth").back().get<mcdt::GroundTruth>()->robots[0].true_pose.position;
  // Displacement of a first-order lag: T - tau (1 - e^{-T/tau}) for T = 10 s, tau = 0.5 s,
  // integrated with 25 ms Euler steps (a few mm off the closed form).
  EXPECT_NEAR(x1.x() - x0.x(), 10.0 - 0.5 * (1 - std::exp(-20.0)), 0.03);
  EXPECT_NEAR(x1.y() - x0.y(), 0.0, 1e-12);
}

TEST(SimWorld, AccelerationLimitBindsBeforeTheLag) {
  // 1 m/s^2 in x, none in y: a 3 m/s step is ramped at 1 m/s^2 (the lag alone would give
  // 6 m/s^2 at first), so after 1 s x has moved 1/2 a t^2 = 0.5 m (Euler: 0.5125 m).
  auto r = open_world({{"robot_ids", std::vector<double>{1}}, {"max_acceleration", std::vector<double>{1.0, 0.0, 0.0}}});
  tick(r, 0.0);
  const auto x0 = r.outputs("truth").back().get<mcdt::GroundTruth>()->robots[0].true_pose.position;
  mcdt::ControlCommand cmd;
  cmd.velocity = {3.0, 1.0, 0.0};
  r.set_trigger("commands");
  r.set_input("commands", cmd, mcdt::Stamp{0, 0, 1});
  ASSERT_TRUE(r.process().ok());
  for (int k = 1; k <= 40; ++k) tick(r, 0.025 * k);
  const auto x1 = r.outputs("truth").back().get<mcdt::GroundTruth>()->robots[0].true_pose.position;
  EXPECT_NEAR(x1.x() - x0.x(), 0.5125, 1e-9);
  // y is unlimited: the first-order lag, 1 - tau (1 - e^{-2}) = 0.568 m (Euler: a few mm off).
  EXPECT_NEAR(x1.y() - x0.y(), 1.0 - 0.5 * (1 - std::exp(-2.0)), 0.02);
}

TEST(SimWorld, ReportedPoseErrorMatchesBiasPlusReportedNoise) {
  auto r = open_world({{"robot_ids", std::vector<double>{1}}, {"bias_walk_variance", std::vector<double>{0, 0, 0}}});
  const int n = 4000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    tick(r, 0.025 * k);
    const auto* pose = r.outputs("pose").back().get<mcdt::PoseWithCovariance>();
    const auto* g = r.outputs("truth").back().get<mcdt::GroundTruth>();
    bias = g->robots[0].position_bias;
    const Eigen::Vector3d e = pose->pose.position - g->robots[0].true_pose.position - bias;
    sum += e;
    sq += e.cwiseProduct(e);
    EXPECT_DOUBLE_EQ(pose->covariance(0, 0), 0.06);
  }
  const Eigen::Vector3d var = sq / n - (sum / n).cwiseProduct(sum / n);
  // Sample variance of n normal draws: relative standard error sqrt(2/n) = 2.2 %.
  EXPECT_NEAR(var.x() / 0.06, 1.0, 0.1);
  EXPECT_NEAR(var.y() / 0.06, 1.0, 0.1);
  EXPECT_NEAR(var.z() / 0.01, 1.0, 0.1);
  EXPECT_GT(bias.norm(), 0.0);  // an initial bias was drawn
}

TEST(SimWorld, SameSeedSameWorldDifferentSeedDifferentWorld) {
  auto a = open_world({{"scenario", std::string("random_walk")}}, 11);
  auto b = open_world({{"scenario", std::string("random_walk")}}, 11);
  auto c = open_world({{"scenario", std::string("random_walk")}}, 12);
  for (int k = 0; k < 100; ++k) tick(a, 0.025 * k), tick(b, 0.025 * k), tick(c, 0.025 * k);
  const auto* ga = a.outputs("truth").back().get<mcdt::GroundTruth>();
  const auto* gb = b.outputs("truth").back().get<mcdt::GroundTruth>();
  const auto* gc = c.outputs("truth").back().get<mcdt::GroundTruth>();
  EXPECT_EQ(ga->person_position, gb->person_position);
  EXPECT_EQ(ga->robots[0].position_bias, gb->robots[0].position_bias);
  EXPECT_NE(ga->person_position, gc->person_position);
}

TEST(SimWorld, RejectsBadParameters) {
  auto r = NodeRunner::create<mcdt::sim::SimWorldNode>();
  auto st = r.open({{"robot_ids", std::vector<double>{1, 1}}});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("twice"), std::string::npos) << st.message();
  auto r2 = NodeRunner::create<mcdt::sim::SimWorldNode>();
  st = r2.open({{"scenario", std::string("dance")}});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("scenario"), std::string::npos) << st.message();
}

}  // namespace

namespace {

// One robot per process (docs/distributed.md): a world that publishes robot 2 only
// publishes exactly robot 2's packets of the whole fleet's world, same noise draws.
TEST(SimWorld, PublishingOneRobotKeepsItsPacketsOfTheFleetRun) {
  auto fleet = open_world({{"robot_ids", std::vector<double>{1, 2, 3}}});
  auto one = open_world({{"robot_ids", std::vector<double>{1, 2, 3}}, {"publish_robot_ids", std::vector<double>{2}}});
  for (int k = 0; k < 20; ++k) {
    tick(fleet, 0.025 * k);
    tick(one, 0.025 * k);
  }
  std::vector<mcdt::Packet> fleet_poses;
  for (const auto& p : fleet.outputs("pose"))
    if (p.stamp().robot_id == 2) fleet_poses.push_back(p);
  const auto& poses = one.outputs("pose");
  ASSERT_EQ(poses.size(), fleet_poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].stamp(), fleet_poses[i].stamp());
    EXPECT_EQ(poses[i].get<mcdt::PoseWithCovariance>()->pose.position,
              fleet_poses[i].get<mcdt::PoseWithCovariance>()->pose.position);
  }
  EXPECT_EQ(one.outputs("camera").size(), 1u);
  for (const auto& v : one.outputs("view")) EXPECT_EQ(v.stamp().robot_id, 2u);
}

TEST(SimWorld, PublishRobotIdsMustBeSimulated) {
  auto r = NodeRunner::create<mcdt::sim::SimWorldNode>();
  auto st = r.open({{"robot_ids", std::vector<double>{1, 2}}, {"publish_robot_ids", std::vector<double>{5}}});
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("publish_robot_ids has 5"), std::string::npos) << st.message();
}

TEST(SimWorld, EpochPutsThePersonWhereTheScenarioIsNow) {
  // Square of 3 m at 1 m/s: 5 s after the epoch the person is 3 m east, 2 m north.
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  auto r = NodeRunner::create<mcdt::sim::SimWorldNode>();
  mcdt::NodeContext ctx;
  ctx.deterministic = false;
  ASSERT_TRUE(r.open({{"scenario", std::string("square")}, {"epoch_unix_s", now - 5.0}}, ctx).ok());
  tick(r, 100.0);
  const auto* truth = r.outputs("truth").at(0).get<mcdt::GroundTruth>();
  ASSERT_NE(truth, nullptr);
  EXPECT_NEAR(truth->person_position.x(), 3.0, 0.05);  // 0.05 m: 50 ms between `now` and the tick
  EXPECT_NEAR(truth->person_position.y(), 2.0, 0.05);
  // Deterministic runs start at 0: an epoch there is a mistake.
  auto d = NodeRunner::create<mcdt::sim::SimWorldNode>();
  EXPECT_FALSE(d.open({{"epoch_unix_s", now}}).ok());
}

}  // namespace
