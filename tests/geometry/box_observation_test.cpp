// The image-space box model (geometry/box_observation.hpp): prediction, Jacobian and noise.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include <mcdt/geometry/box_observation.hpp>
#include <mcdt/geometry/pinhole.hpp>

#include "scenario.hpp"

namespace mcdt::geometry {
namespace {

using testing::random_scenario;
using testing::Scenario;

BoxObservation observation_of(const Scenario& s) {
  BoxObservation o;
  o.box = s.box;
  o.edge_variances = s.ev;
  o.intrinsics = s.K;
  o.mount = s.mount;
  o.pose = s.robot;
  o.height = PersonHeightPrior{s.H, 0.1};
  return o;
}

// On 300 random geometries (3-60 m, up to the image corners, pitch 0-80 deg): the true
// centroid predicts the box the model built (head row, feet row, centre column), the
// Jacobian matches central differences, and the pose part of R matches a 4000-sample
// Monte-Carlo of the pose covariance (each sd within 10 %).
TEST(BoxObservation, PredictsTheModelBoxWithFiniteDifferenceJacobianAndMonteCarloNoise) {
  std::mt19937_64 rng(42);
  double worst_jac = 0, worst_sd = 0;
  for (int g = 0; g < 300; ++g) {
    const Scenario s = random_scenario(rng);
    BoxObservation obs = observation_of(s);
    obs.mount.covariance.reset();
    obs.height.stddev = 0;
    obs.edge_variances = {0, 0, 0, 0};
    auto pred = predict_box(obs, s.P);
    ASSERT_TRUE(pred.ok()) << pred.status().to_string();
    EXPECT_LT((pred->predicted - obs.measured()).norm(), 1e-6);
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[i] = 1e-5 * std::max(1.0, s.distance);
      auto a = predict_box(obs, s.P + d), b = predict_box(obs, s.P - d);
      ASSERT_TRUE(a.ok() && b.ok());
      const Eigen::Vector3d fd = (a->predicted - b->predicted) / (2 * d[i]);
      const double scale = std::max(1.0, pred->d_centroid.col(i).norm());
      worst_jac = std::max(worst_jac, (fd - pred->d_centroid.col(i)).norm() / scale);
    }
    // Monte-Carlo of the pose covariance (small enough here to stay first order).
    const testing::GaussianSampler<6> pose(s.robot.covariance * 0.01);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d M2 = Eigen::Matrix3d::Zero();
    const int N = 4000;
    BoxObservation noisy = obs;
    int used = 0;
    for (int k = 0; k < N; ++k) {
      const Vector6d w = pose(rng);
      noisy.pose.pose.position = obs.pose.pose.position + w.head<3>();
      noisy.pose.pose.rpy = obs.pose.pose.rpy + w.tail<3>();
      auto p = predict_box(noisy, s.P);
      if (!p) continue;
      mean += p->predicted;
      M2 += p->predicted * p->predicted.transpose();
      ++used;
    }
    ASSERT_GT(used, N * 9 / 10);
    mean /= used;
    const Eigen::Matrix3d C = M2 / used - mean * mean.transpose();
    obs.pose.covariance = s.robot.covariance * 0.01;
    auto with_pose = predict_box(obs, s.P);
    ASSERT_TRUE(with_pose.ok());
    for (int i = 0; i < 3; ++i) {
      const double sd_mc = std::sqrt(C(i, i)), sd = std::sqrt(with_pose->noise(i, i));
      if (sd_mc < 1e-3) continue;
      worst_sd = std::max(worst_sd, std::abs(sd - sd_mc) / sd_mc);
    }
  }
  std::printf("[ box_observation ] 300 geometries: worst Jacobian error %.2e (relative), worst pose-noise sd "
              "error %.1f %%\n",
              worst_jac, 100 * worst_sd);
  EXPECT_LT(worst_jac, 1e-4);
  EXPECT_LT(worst_sd, 0.10);
}

TEST(BoxObservation, NoiseTermsAndLinearizationPose) {
  std::mt19937_64 rng(7);
  const Scenario s = random_scenario(rng);
  BoxObservation obs = observation_of(s);
  obs.pose.covariance.setZero();
  obs.mount.covariance.reset();
  obs.height.stddev = 0;
  obs.edge_variances = {4, 9, 16, 36};
  auto p = predict_box(obs, s.P);
  ASSERT_TRUE(p.ok());
  // Only the edges: top, bottom, and the centre column's (left + right) / 4.
  EXPECT_NEAR(p->noise(0, 0), 4, 1e-9);
  EXPECT_NEAR(p->noise(1, 1), 9, 1e-9);
  EXPECT_NEAR(p->noise(2, 2), 13, 1e-9);
  EXPECT_NEAR(p->noise(0, 1), 0, 1e-9);
  // The height prior moves top and bottom apart, never the centre column.
  obs.height.stddev = 0.1;
  auto h = predict_box(obs, s.P);
  ASSERT_TRUE(h.ok());
  EXPECT_GT(h->noise(0, 0), 4);
  EXPECT_GT(h->noise(1, 1), 9);
  EXPECT_NEAR(h->noise(2, 2), 13, 1e-9);
  EXPECT_LT(h->noise(0, 1), 0);  // anti-correlated
  // A linearization pose changes the Jacobian, never the prediction.
  obs.linearization_pose = obs.pose.pose;
  obs.linearization_pose->position += Eigen::Vector3d(1, -1, 0.5);
  auto l = predict_box(obs, s.P);
  ASSERT_TRUE(l.ok());
  EXPECT_LT((l->predicted - h->predicted).norm(), 1e-9);
  EXPECT_GT((l->d_centroid - h->d_centroid).norm(), 1e-3);
  // The offset estimator's own update leaves the applied offset's covariance out.
  obs.linearization_pose.reset();
  obs.pose.covariance.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * 0.5;
  obs.applied_offset_covariance = Eigen::Matrix3d::Identity() * 0.5;
  BoxPredictionOptions without;
  without.pose_noise = PoseNoise::kWithoutAppliedOffset;
  auto w = predict_box(obs, s.P, without);
  ASSERT_TRUE(w.ok());
  EXPECT_LT((w->noise - h->noise).norm(), 1e-9);
}

TEST(BoxObservation, BadInputIsRejectedWithAReason) {
  std::mt19937_64 rng(9);
  const Scenario s = random_scenario(rng);
  BoxObservation obs = observation_of(s);
  auto nan_p = predict_box(obs, Eigen::Vector3d(std::nan(""), 0, 0));
  ASSERT_FALSE(nan_p.ok());
  EXPECT_EQ(nan_p.status().code(), StatusCode::kInvalidArgument);
  obs.edge_variances.top = -1;
  auto neg = predict_box(obs, s.P);
  ASSERT_FALSE(neg.ok());
  EXPECT_NE(neg.status().message().find("edge variances"), std::string::npos);
  obs = observation_of(s);
  obs.box.left = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(predict_box(obs, s.P).ok());
  // Behind the camera: OutOfRange (the tracker falls back to z, Q).
  obs = observation_of(s);
  const Eigen::Vector3d C = camera_in_world(s.robot.pose, s.mount).t;
  auto behind = predict_box(obs, C - (s.P - C));
  ASSERT_FALSE(behind.ok());
  EXPECT_EQ(behind.status().code(), StatusCode::kOutOfRange);
}

}  // namespace
}  // namespace mcdt::geometry
