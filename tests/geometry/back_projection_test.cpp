// Back-projection: Monte-Carlo agreement over >= 1000 random geometries, person points,
// bad input.

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "mcdt/geometry/back_projection.hpp"
#include "scenario.hpp"

namespace mcdt::testing {
namespace {

struct BpSummary {
  int fails = 0, skipped = 0, fallback = 0;
  double worst_sd = 0, worst_mean = 0;
};

/// `n` random geometries; the point's sd per axis is up to `max_rel_sd` of its distance,
/// the robot's position sd (random, up to 0.3 m) is scaled down to at most
/// `max_rel_pose_sd` of the distance and its attitude sd (up to 2 deg) to `max_att_deg`.
BpSummary run_monte_carlo(uint64_t seed, int n, double max_rel_sd, double max_rel_pose_sd,
                          double max_att_deg, Propagation prop, bool strict, const char* label) {
  constexpr int kSamples = 20000;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  BpSummary sum;
  for (int g = 0; g < n; ++g) {
    Scenario s = random_scenario(rng);
    {
      const Vector6d psd = s.robot.covariance.diagonal().cwiseSqrt();
      const double cp = std::min(1.0, max_rel_pose_sd * s.distance / std::max(1e-12, psd.head<3>().maxCoeff()));
      const double ca = std::min(1.0, deg(max_att_deg) / std::max(1e-12, psd.tail<3>().maxCoeff()));
      Vector6d d;
      d << cp, cp, cp, ca, ca, ca;
      s.robot.covariance = d.asDiagonal() * s.robot.covariance * d.asDiagonal();
    }
    Eigen::Vector3d sd = s.distance * max_rel_sd * Eigen::Vector3d(U(rng), U(rng), U(rng));
    const Eigen::Matrix3d C = random_covariance<3>(rng, sd);
    auto px = back_project(s.K, s.robot, s.mount, s.P, C, prop);
    EXPECT_TRUE(px.ok()) << px.status().to_string();
    if (!px.ok()) continue;
    sum.fallback += px->propagation_used != prop;
    const GaussianSampler<3> xs(C);
    const GaussianSampler<6> ps(s.robot.covariance);
    const bool mu = s.mount.covariance.has_value();
    const GaussianSampler<6> ms(mu ? *s.mount.covariance : Matrix6d::Zero().eval());
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(kSamples);
    for (int k = 0; k < kSamples; ++k) {
      Pose p = s.robot.pose;
      const Vector6d dp = ps(rng);
      p.position += dp.head<3>();
      p.rpy += dp.tail<3>();
      CameraMount m = s.mount;
      if (mu) {
        const Vector6d dm = ms(rng);
        m.t_BC += dm.head<3>();
        m.R_BC = rotation_from_vector(dm.tail<3>()) * s.mount.R_BC;
      }
      auto r = project_world_point(s.K, p, m, s.P + xs(rng));
      if (!r) continue;
      pts.push_back(r->pixel);
    }
    if (pts.size() < kSamples * 0.999) {
      ++sum.skipped;
      continue;
    }
    for (auto& x : pts) mean += x;
    mean /= double(pts.size());
    for (auto& x : pts) cov += (x - mean) * (x - mean).transpose();
    cov /= double(pts.size() - 1);
    double sd_err = 0;
    for (int i = 0; i < 2; ++i) sd_err = std::max(sd_err, std::abs(std::sqrt(px->covariance(i, i) / cov(i, i)) - 1));
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(px->covariance);
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d e = es.eigenvectors().col(i);
      sd_err = std::max(sd_err, std::abs(std::sqrt(es.eigenvalues()[i] / e.dot(cov * e)) - 1));
    }
    const double mean_err = (px->mean - mean).norm() / std::sqrt(es.eigenvalues().maxCoeff());
    sum.worst_sd = std::max(sum.worst_sd, sd_err);
    sum.worst_mean = std::max(sum.worst_mean, mean_err);
    if (sd_err > 0.10 || mean_err > 0.05) {
      ++sum.fails;
      if (strict) {
        ADD_FAILURE() << label << " geometry " << g << ": distance " << s.distance << ", sd err "
                      << sd_err << ", mean err " << mean_err;
      }
    }
  }
  std::printf("[ back_project MC ] %s: %d geometries x %d samples: worst sd err %.3f, worst mean "
              "err %.3f (of largest sd), %d outside 10 %%/5 %%, %d skipped, %d fell back\n",
              label, n, kSamples, sum.worst_sd, sum.worst_mean, sum.fails, sum.skipped, sum.fallback);
  return sum;
}

// First order, the default, holds while the spread is small against the distance: point
// sd up to 2.5 % of the distance per axis, robot position sd up to 1 % of it, attitude sd
// up to 1 deg (plus the mount noise).
TEST(BackProjection, MonteCarloAgreesFirstOrderOnThousandGeometries) {
  const BpSummary s = run_monte_carlo(77, 1000, 0.025, 0.01, 1.0, Propagation::kFirstOrder, true,
                                      "first order, point sd <= 2.5 %, pose sd <= 1 % / 1 deg");
  EXPECT_EQ(s.fails, 0);
  EXPECT_EQ(s.skipped, 0);
}

// Point sd up to 6 % of the distance and the full random pose noise (position up to
// 0.3 m even at 3 m, attitude up to 2 deg): the perspective/rotation bias of the mean
// exceeds 5 % of the sd for first order; the unscented option agrees everywhere.
TEST(BackProjection, MonteCarloAgreesUnscentedOnThousandGeometriesWithLargerSpread) {
  const BpSummary ut = run_monte_carlo(78, 1000, 0.06, 1.0, 90.0, Propagation::kUnscented, true,
                                       "unscented, point sd <= 6 %, full pose noise");
  EXPECT_EQ(ut.fails, 0);
  EXPECT_EQ(ut.skipped, 0);
  EXPECT_EQ(ut.fallback, 0);
  const BpSummary fo = run_monte_carlo(78, 300, 0.06, 1.0, 90.0, Propagation::kFirstOrder, false,
                                       "first order, same spread (reported)");
  EXPECT_GT(fo.fails, ut.fails);
}

TEST(BackProjection, PersonPointsAndHeightPrior) {
  const Eigen::Vector3d P(5, 6, 0.845);
  const Eigen::Matrix3d C = Eigen::Matrix3d::Identity() * 0.04;
  const PersonPoints pts = person_points(P, C, {1.69, 0.1});
  EXPECT_NEAR((pts.head - Eigen::Vector3d(5, 6, 1.69)).norm(), 0, 1e-15);
  EXPECT_NEAR((pts.feet - Eigen::Vector3d(5, 6, 0.0)).norm(), 0, 1e-15);
  EXPECT_NEAR(pts.head_cov(2, 2), 0.04 + 0.0025, 1e-15);
  EXPECT_NEAR(pts.center_cov(2, 2), 0.04, 1e-15);
  // Back-projecting the person reproduces the box the measurement model inverts.
  const CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  PoseWithCovariance robot;
  robot.pose = {{0, 0, 8}, {0, 0, std::atan2(6, 5)}};
  const CameraMount mount = CameraMount::reference();
  auto img = back_project_person(K, robot, mount, P, C);
  ASSERT_TRUE(img.ok()) << img.status().to_string();
  BoundingBox box{img->head.mean.y(), img->feet.mean.y(), img->center.mean.x() - 10, img->center.mean.x() + 10};
  auto back = solve_person_centroid(box, 1.69, K, robot.pose, mount);
  ASSERT_TRUE(back.ok());
  EXPECT_LT((*back - P).norm(), 1e-9);
  EXPECT_LT(img->head.mean.y(), img->center.mean.y());
  EXPECT_LT(img->center.mean.y(), img->feet.mean.y());
}

TEST(BackProjection, RejectsBadInputAndBehindCamera) {
  const CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  PoseWithCovariance robot;
  robot.pose.position = {0, 0, 8};
  const CameraMount mount = CameraMount::reference();
  const Eigen::Vector3d P(8, 0, 0.845);
  const Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  ASSERT_TRUE(back_project(K, robot, mount, P, C).ok());
  EXPECT_EQ(back_project(K, robot, mount, Eigen::Vector3d(NAN, 0, 0), C).status().code(), StatusCode::kInvalidArgument);
  Eigen::Matrix3d bad = C;
  bad(0, 0) = -1;
  EXPECT_EQ(back_project(K, robot, mount, P, bad).status().code(), StatusCode::kInvalidArgument);
  bad = C;
  bad(0, 2) = 0.5;
  EXPECT_EQ(back_project(K, robot, mount, P, bad).status().code(), StatusCode::kInvalidArgument);
  auto behind = back_project(K, robot, mount, Eigen::Vector3d(-8, 0, 0.845), C);
  EXPECT_EQ(behind.status().code(), StatusCode::kOutOfRange);
  std::printf("  behind camera -> %s\n", behind.status().to_string().c_str());
}

}  // namespace
}  // namespace mcdt::testing
