// ekf_decel node: out-of-sequence delivery, nearest neighbour, gate, resets, the
// decelerating model, bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "sim_support.hpp"

namespace mcdt::simtest {
namespace {

struct Msg {
  TimeNs capture;
  std::uint32_t robot;
  WorldMeasurements wm;
};

/// Two robots measuring a person walking at 1.4 m/s along a gentle curve.
std::vector<Msg> scenario(std::uint64_t seed, double duration) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Msg> out;
  for (int robot = 1; robot <= 2; ++robot) {
    Eigen::Matrix3d L;  // Q = L L^T, elongated along each robot's viewing ray
    if (robot == 1)
      L << 0.6, 0, 0, 0.2, 0.3, 0, 0.1, 0, 0.15;
    else
      L << 0.3, 0, 0, -0.1, 0.6, 0, 0, 0.1, 0.15;
    const Eigen::Matrix3d Q = L * L.transpose();
    for (double t = robot == 1 ? 0.0 : 0.1285; t < duration; t += 0.257) {
      const Eigen::Vector3d P(1.4 * t, 3.0 * std::sin(0.1 * t), 0.845);
      Msg m;
      m.capture = from_seconds(t);
      m.robot = std::uint32_t(robot);
      m.wm.robot_id = m.robot;
      m.wm.measurements.push_back({P + L * Eigen::Vector3d(n(rng), n(rng), n(rng)), Q, 0.9f});
      out.push_back(m);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Msg& a, const Msg& b) { return a.capture < b.capture; });
  return out;
}

NodeRunner open_tracker(std::map<std::string, ParamValue> p = {}) {
  NodeRunner r = NodeRunner::create<nodes::EkfDecelNode>();
  EXPECT_TRUE(r.open(p).ok());
  return r;
}

void send(NodeRunner& r, const Msg& m, std::uint64_t seq = 0) {
  r.set_input("measurements", m.wm, Stamp{m.capture, seq, m.robot});
  ASSERT_TRUE(r.process().ok());
}

Msg single(double t, const Eigen::Vector3d& z, double var = 0.2, std::uint32_t robot = 1) {
  Msg m;
  m.capture = from_seconds(t);
  m.robot = robot;
  m.wm.robot_id = robot;
  m.wm.measurements.push_back({z, Eigen::Matrix3d::Identity() * var, 0.9f});
  return m;
}

TEST(EkfDecel, OutOfSequenceDeliveryEqualsInOrderDelivery) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const std::vector<Msg> msgs = scenario(seed, 60.0);
    NodeRunner in_order = open_tracker();
    for (const auto& m : msgs) send(in_order, m);
    // Random 0-300 ms network delays: deliver by arrival time.
    std::mt19937_64 rng(seed + 100);
    std::uniform_real_distribution<double> delay(0.0, 0.3);
    std::vector<std::pair<double, std::size_t>> arrivals;
    for (std::size_t i = 0; i < msgs.size(); ++i) arrivals.push_back({seconds(msgs[i].capture) + delay(rng), i});
    std::sort(arrivals.begin(), arrivals.end());
    std::size_t out_of_order = 0;
    for (std::size_t k = 1; k < arrivals.size(); ++k) out_of_order += arrivals[k].second < arrivals[k - 1].second;
    NodeRunner shuffled = open_tracker();
    for (const auto& a : arrivals) send(shuffled, msgs[a.second]);

    const Track* A = in_order.outputs("track").back().get<Track>();
    const Track* B = shuffled.outputs("track").back().get<Track>();
    ASSERT_TRUE(A && B);
    const auto& sb = shuffled.node<nodes::EkfDecelNode>().stats();
    std::printf("[ ekf_decel ] seed %llu: %zu messages, %zu delivered out of order, %llu re-filtered, %llu rebuilt, "
                "%llu dropped; max |state diff| %.2e, max |cov diff| %.2e\n",
                (unsigned long long)seed, msgs.size(), out_of_order, (unsigned long long)sb.reordered,
                (unsigned long long)sb.rebuilt, (unsigned long long)sb.dropped_too_old,
                (A->state - B->state).cwiseAbs().maxCoeff(), (A->covariance - B->covariance).cwiseAbs().maxCoeff());
    EXPECT_GT(out_of_order, 10u);
    EXPECT_GT(sb.reordered, 10u);
    EXPECT_EQ(sb.dropped_too_old, 0u);
    EXPECT_EQ(A->time, B->time);
    EXPECT_TRUE(A->initialized && B->initialized);
    EXPECT_LT((A->state - B->state).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((A->covariance - B->covariance).cwiseAbs().maxCoeff(), 1e-9);
    // And the track is right.
    const double t = seconds(A->time);
    EXPECT_LT((A->state.head<2>() - Eigen::Vector2d(1.4 * t, 3.0 * std::sin(0.1 * t))).norm(), 1.0);
  }
}

TEST(EkfDecel, ConfirmationNearestNeighbourAndGate) {
  NodeRunner r = open_tracker();
  const Eigen::Vector3d P(5, 5, 0.85);
  send(r, single(0.0, P));
  EXPECT_FALSE(r.last<Track>("track")->initialized) << "one measurement is not a confirmed track";
  send(r, single(0.25, P));
  EXPECT_FALSE(r.last<Track>("track")->initialized);
  send(r, single(0.5, P));
  EXPECT_TRUE(r.last<Track>("track")->initialized) << "M = 3 agreeing hits (the start included)";
  for (int i = 3; i < 12; ++i) send(r, single(0.25 * i, P));

  // Two boxes in one frame: a false one 6 m away (listed first, higher score), the true one.
  Msg two = single(3.0, P + Eigen::Vector3d(6, 0, 0));
  two.wm.measurements[0].score = 0.99f;
  two.wm.measurements.push_back({P + Eigen::Vector3d(0.1, 0, 0), Eigen::Matrix3d::Identity() * 0.2, 0.5f});
  send(r, two);
  const Track* tr = r.last<Track>("track");
  EXPECT_LT((tr->state.head<3>() - P).norm(), 0.2) << "nearest neighbour must pick the true box";
  EXPECT_EQ(r.node<nodes::EkfDecelNode>().stats().nn_discarded, 1u);

  // An outlier 15 m away is gated out: the state does not move towards it.
  const Eigen::Vector3d before = tr->state.head<3>();
  send(r, single(3.25, P + Eigen::Vector3d(0, 15, 0)));
  tr = r.last<Track>("track");
  EXPECT_EQ(r.node<nodes::EkfDecelNode>().stats().gated_out, 1u);
  EXPECT_LT((tr->state.head<3>() - before).norm(), 0.05);
  EXPECT_TRUE(tr->initialized);
}

// (These two follow the filter alone: a confirmed track is otherwise lost after 2 s
// without updates, before any gap reset; track_lifecycle_node_test.cpp tests that.)
TEST(EkfDecel, ResetAfterAGapAndOnABackwardsJump) {
  NodeRunner r = open_tracker({{"lost_after_s", 1e6}});
  for (int i = 0; i < 40; ++i) send(r, single(0.25 * i, Eigen::Vector3d(0, 0, 0.85)));
  EXPECT_TRUE(r.last<Track>("track")->initialized);
  // 15 s later somewhere else: new track, unconfirmed, at the new place.
  send(r, single(0.25 * 39 + 15.0, Eigen::Vector3d(30, 0, 0.85)));
  const auto& s = r.node<nodes::EkfDecelNode>().stats();
  EXPECT_EQ(s.resets_gap, 1u);
  EXPECT_FALSE(r.last<Track>("track")->initialized);
  EXPECT_LT((r.last<Track>("track")->state.head<3>() - Eigen::Vector3d(30, 0, 0.85)).norm(), 1e-9);
  for (int i = 1; i < 40; ++i) send(r, single(0.25 * 39 + 15.0 + 0.25 * i, Eigen::Vector3d(30, 0, 0.85)));
  // The clock jumps back 20 s (beyond the cache): restart from there.
  send(r, single(10.0, Eigen::Vector3d(-5, 0, 0.85)));
  EXPECT_EQ(s.resets_backward, 1u);
  EXPECT_LT((r.last<Track>("track")->state.head<3>() - Eigen::Vector3d(-5, 0, 0.85)).norm(), 1e-9);
  EXPECT_EQ(seconds(r.last<Track>("track")->time), 10.0);
}

TEST(EkfDecel, SlightlyTooOldIsDroppedAndCounted) {
  NodeRunner r = open_tracker({{"cache_size", std::int64_t{3}}});
  for (int i = 0; i < 10; ++i) send(r, single(0.1 * i, Eigen::Vector3d(0, 0, 0.85)));
  const Track before = *r.last<Track>("track");
  send(r, single(0.35, Eigen::Vector3d(0, 0, 0.85)));  // older than the 3-entry cache, 0.55 s back
  EXPECT_EQ(r.node<nodes::EkfDecelNode>().stats().dropped_too_old, 1u);
  EXPECT_EQ(r.last<Track>("track")->state, before.state);
  EXPECT_EQ(r.node<nodes::EkfDecelNode>().stats().resets_backward, 0u);
}

TEST(EkfDecel, ComesToRestWithoutMeasurementsWhileCovarianceGrows) {
  NodeRunner r = open_tracker({{"lost_after_s", 1e6}});
  for (int i = 0; i <= 40; ++i) send(r, single(0.25 * i, Eigen::Vector3d(1.4 * 0.25 * i, 0, 0.85), 0.05));
  const Track moving = *r.last<Track>("track");
  // The decelerating model under-estimates a constant speed (it expects decay).
  EXPECT_GT(moving.state[3], 0.7);
  double last_trace = moving.covariance.topLeftCorner<3, 3>().trace();
  Eigen::Vector3d p_at_15s;
  for (int k = 1; k <= 80; ++k) {  // 20 s of "detector ran, found nothing"
    Msg empty;
    empty.capture = moving.time + from_seconds(0.25 * k);
    empty.robot = 1;
    empty.wm.robot_id = 1;
    send(r, empty);
    const Track* tr = r.last<Track>("track");
    const double trace = tr->covariance.topLeftCorner<3, 3>().trace();
    EXPECT_GT(trace, last_trace);
    last_trace = trace;
    if (k == 60) p_at_15s = tr->state.head<3>();
  }
  const Track* tr = r.last<Track>("track");
  EXPECT_LT(tr->state.segment<3>(3).norm(), 0.01 * 1.4 + 1e-3) << "velocity decays (to 10 % per 3 s)";
  EXPECT_LT((tr->state.head<3>() - p_at_15s).norm(), 0.05) << "the position comes to rest";
  // Rest point p + v / lambda: about 1.4 * 3 / ln 10 = 1.82 m beyond the last position.
  EXPECT_NEAR(tr->state.x() - moving.state.x(), moving.state[3] * 3.0 / std::log(10.0), 0.05);
}

TEST(EkfDecel, InvalidMeasurementsAreCountedAndNeverFused) {
  NodeRunner r = open_tracker();
  for (int i = 0; i < 5; ++i) send(r, single(0.25 * i, Eigen::Vector3d(0, 0, 0.85)));
  const Track before = *r.last<Track>("track");
  Msg nan = single(1.5, Eigen::Vector3d(std::nan(""), 0, 0.85));
  send(r, nan);
  EXPECT_TRUE(r.last_did_not_run());
  EXPECT_NE(r.last_did_not_run_reason().find("NaN"), std::string::npos) << r.last_did_not_run_reason();
  EXPECT_EQ(r.emitted_last_run("track"), 0u);
  Msg npd = single(1.5, Eigen::Vector3d(0, 0, 0.85));
  npd.wm.measurements[0].covariance(2, 2) = -1;
  send(r, npd);
  EXPECT_TRUE(r.last_did_not_run());
  EXPECT_NE(r.last_did_not_run_reason().find("positive definite"), std::string::npos) << r.last_did_not_run_reason();
  Msg inf = single(1.5, Eigen::Vector3d(0, 0, 0.85));
  inf.wm.measurements[0].covariance(0, 0) = INFINITY;
  send(r, inf);
  EXPECT_EQ(r.node<nodes::EkfDecelNode>().stats().invalid, 3u);
  // Still the same track, and the next good one fuses normally.
  send(r, single(1.5, Eigen::Vector3d(0, 0, 0.85)));
  EXPECT_FALSE(r.last_did_not_run());
  EXPECT_TRUE(r.last<Track>("track")->state.allFinite());
  EXPECT_EQ(r.node<nodes::EkfDecelNode>().stats().fused, 6u);
  (void)before;
}


// Depth-dependent covariances bias the fused estimate toward the camera; depth_rescale
// (covariance evaluated at the predicted depth) removes most of it.
TEST(EkfDecelDepth, RescaleRemovesTheBiasTowardTheCamera) {
  auto depth_bias = [](bool rescale) {
    double sum = 0;
    const int seeds = 20;
    for (int seed = 0; seed < seeds; ++seed) {
      std::mt19937_64 rng(1000 + seed);
      std::normal_distribution<double> n(0.0, 1.0);
      NodeRunner r = open_tracker({{"depth_rescale", rescale}, {"velocity_noise", std::vector<double>{0.01, 0.01, 0.01}}});
      const Eigen::Vector3d cam(-10, 0, 0), P(0, 0, 0.845);
      const Eigen::Vector3d ray = (P - cam).normalized();
      for (int k = 0; k < 200; ++k) {
        // Depth measured with 20 % relative noise; covariance from the measured depth, as
        // a box-height depth would have; 0.1 m across the ray.
        const double d = (P - cam).norm() * (1 + 0.2 * n(rng));
        const Eigen::Vector3d z = cam + d * ray + Eigen::Vector3d(0, 0.1 * n(rng), 0.1 * n(rng));
        Eigen::Matrix3d Q = 0.01 * Eigen::Matrix3d::Identity() + (0.2 * d) * (0.2 * d) * ray * ray.transpose();
        Msg m;
        m.capture = from_seconds(0.257 * k);
        m.robot = 1;
        m.wm.robot_id = 1;
        m.wm.robot_pose.pose.position = cam;
        m.wm.measurements.push_back({z, Q, 0.9f});
        send(r, m, std::uint64_t(k));
      }
      const Track* t = r.last<Track>("track");
      EXPECT_NE(t, nullptr);
      if (t) sum += (t->state.head<3>() - P).dot(ray);
    }
    return sum / seeds;
  };
  const double plain = depth_bias(false), rescaled = depth_bias(true);
  std::printf("mean depth error: %.3f m without, %.3f m with depth_rescale\n", plain, rescaled);
  EXPECT_LT(plain, -0.3);                          // biased toward the camera
  EXPECT_LT(std::abs(rescaled), std::abs(plain) / 3);
}

// update_space image: the tracker updates with the box itself. A standing person seen by one
// camera at the paper's geometry through a fixed ROI with the paper's edge noise; the mean
// range error over 20 seeds against world-space updates of the same boxes.
TEST(EkfDecelImage, BoxUpdatesRemoveTheRangeBiasOfTheConvertedMeasurement) {
  const CameraInfo cam = reference_camera();
  const Eigen::Vector3d P(0, 0, 0.845);
  const Pose pose = observer_pose(P, 0.0);
  const BoundingBox tb = *true_box(cam, pose, P, 1.69);
  RegionOfInterest roi;
  roi.height = 3.0 * tb.height();
  roi.width = roi.height * 4.0 / 3.0;
  roi.x = tb.center_u() - 0.5 * roi.width;
  roi.y = 0.5 * (tb.top + tb.bottom) - 0.5 * roi.height;
  const geometry::ImageRect rect{roi.x, roi.y, roi.width, roi.height};
  PoseWithCovariance robot;
  robot.pose = pose;
  robot.covariance = geometry::Matrix6d::Identity() * 1e-8;
  const Eigen::Vector3d ray = (P - pose.position).normalized();
  auto range_bias = [&](const std::string& space, std::size_t* box_updates) {
    double sum = 0;
    const int seeds = 20;
    for (int seed = 0; seed < seeds; ++seed) {
      std::mt19937_64 rng(2000 + seed);
      NodeRunner r = open_tracker({{"update_space", space}, {"velocity_noise", std::vector<double>{0.01, 0.01, 0.01}}});
      for (int k = 0; k < 200; ++k) {
        auto nb = noisy_box(tb, roi, rng, false);
        if (!nb) continue;
        const geometry::EdgeVariances ev = geometry::edge_variances(*nb, rect);
        auto m = geometry::box_to_world(*nb, ev, cam.intrinsics, cam.mount, robot);
        if (!m) continue;
        Msg msg;
        msg.capture = from_seconds(0.257 * k);
        msg.robot = 1;
        msg.wm.robot_id = 1;
        msg.wm.robot_pose = robot;
        msg.wm.measurements.push_back(
            {m->z, m->Q, 0.9f, geometry::BoxObservation{*nb, ev, cam.intrinsics, cam.mount, robot, {}, {}, {}}});
        send(r, msg, std::uint64_t(k));
      }
      const Track* t = r.last<Track>("track");
      EXPECT_NE(t, nullptr);
      if (t) sum += (t->state.head<3>() - P).dot(ray);
      *box_updates += r.node<nodes::EkfDecelNode>().box_updates();
    }
    return sum / seeds;
  };
  std::size_t world_boxes = 0, image_boxes = 0;
  const double world = range_bias("world", &world_boxes), image = range_bias("image", &image_boxes);
  std::printf("mean range error along the line of sight: world %.3f m, image %.3f m (%zu box updates)\n", world,
              image, image_boxes);
  EXPECT_EQ(world_boxes, 0u);
  EXPECT_GT(image_boxes, 3000u);
  EXPECT_GT(std::abs(world), 0.2);
  EXPECT_LT(std::abs(image), std::abs(world) / 3);
}

TEST(EkfDecelImage, MeasurementsWithoutABoxUseZAndAreCounted) {
  NodeRunner r = open_tracker({{"update_space", std::string("image")}});
  for (int k = 0; k < 5; ++k) {
    Msg m;
    m.capture = from_seconds(0.25 * k);
    m.robot = 2;
    m.wm.robot_id = 2;
    m.wm.measurements.push_back({Eigen::Vector3d(1, 2, 0.85), Eigen::Matrix3d::Identity() * 0.2, 0.9f, std::nullopt});
    send(r, m, std::uint64_t(k));
  }
  const auto& node = r.node<nodes::EkfDecelNode>();
  EXPECT_EQ(node.stats().without_box, 5u);
  EXPECT_EQ(node.box_updates(), 0u);
  EXPECT_EQ(node.stats().fused, 5u);
  ASSERT_NE(r.last<Track>("track"), nullptr);
  EXPECT_NEAR(r.last<Track>("track")->state.x(), 1.0, 0.1);
}
}  // namespace
}  // namespace mcdt::simtest
