// Box -> world measurement: exact inversion, Monte-Carlo agreement of the propagated
// covariance over >= 1000 random geometries, no NaN up to the image corners, bad input.

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "mcdt/geometry/box_measurement.hpp"
#include "scenario.hpp"

namespace mcdt::testing {
namespace {

constexpr int kGeometries = 1000;
constexpr int kSamples = 20000;

TEST(BoxToWorld, PointSolutionInvertsTheBoxModelExactly) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 300; ++i) {
    const Scenario s = random_scenario(rng);
    auto P = solve_person_centroid(s.box, s.H, s.K, s.robot.pose, s.mount);
    ASSERT_TRUE(P.ok()) << P.status().to_string();
    EXPECT_LT((*P - s.P).norm(), 1e-9 * s.distance) << "geometry " << i;
  }
}

TEST(BoxToWorld, ReferenceExampleLevelCamera) {
  // Camera at 1.5 m height looking at the horizon, person 10 m ahead: its box is
  // symmetric about the horizon row and the depth is f H / (bottom - top).
  const CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  CameraMount mount = CameraMount::pitched_down(0.0, Eigen::Vector3d::Zero());
  PoseWithCovariance robot;
  robot.pose.position = {0, 0, 0.845};  // camera at the person's centroid height
  const double f = K.fx, H = 1.69, d = 10.0;
  BoundingBox box{K.cy - f * H / 2 / d, K.cy + f * H / 2 / d, K.cx - 20, K.cx + 20};
  auto m = box_to_world(box, EdgeVariances{1, 1, 1, 1}, K, mount, robot, {H, 0.0},
                        {Propagation::kFirstOrder, MeasurementMean::kPoint});
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  EXPECT_NEAR(m->z.x(), d, 1e-9);  // yaw 0: forward = east
  EXPECT_NEAR(m->z.y(), 0, 1e-9);
  EXPECT_NEAR(m->z.z(), 0.845, 1e-9);
  EXPECT_NEAR(m->depth, d, 1e-9);
  // First-order depth variance d^2 (sigma_dv^2 / dv^2) with sigma_dv^2 = 2 px^2.
  const double dv = box.height();
  EXPECT_NEAR(m->Q(0, 0), d * d * 2.0 / (dv * dv), 1e-9);
}

struct McStats {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  int failed = 0;
};

McStats monte_carlo(const Scenario& s, const PersonHeightPrior& hp, std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  const GaussianSampler<6> pose_noise(s.robot.covariance);
  const bool mount_unc = s.mount.covariance.has_value();
  const GaussianSampler<6> mount_noise(mount_unc ? *s.mount.covariance : Matrix6d::Zero().eval());
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(kSamples);
  McStats st;
  for (int k = 0; k < kSamples; ++k) {
    BoundingBox b = s.box;
    b.top += std::sqrt(s.ev.top) * n01(rng);
    b.bottom += std::sqrt(s.ev.bottom) * n01(rng);
    b.left += std::sqrt(s.ev.left) * n01(rng);
    b.right += std::sqrt(s.ev.right) * n01(rng);
    const double H = hp.mean + hp.stddev * n01(rng);
    Pose p = s.robot.pose;
    const Vector6d dp = pose_noise(rng);
    p.position += dp.head<3>();
    p.rpy += dp.tail<3>();
    CameraMount m = s.mount;
    if (mount_unc) {
      const Vector6d dm = mount_noise(rng);
      m.t_BC += dm.head<3>();
      m.R_BC = rotation_from_vector(dm.tail<3>()) * s.mount.R_BC;
    }
    auto P = solve_person_centroid(b, H, s.K, p, m);
    if (!P) {
      ++st.failed;
      continue;
    }
    pts.push_back(*P);
  }
  for (auto& x : pts) st.mean += x;
  st.mean /= double(pts.size());
  for (auto& x : pts) st.cov += (x - st.mean) * (x - st.mean).transpose();
  st.cov /= double(pts.size() - 1);
  return st;
}

struct Agreement {
  double worst_sd_ratio_err = 0;  // max |sd_prop / sd_mc - 1| over diag and principal axes
  double mean_err = 0;            // |mean_prop - mean_mc| / largest sd
};

Agreement compare(const Eigen::Vector3d& z, const Eigen::Matrix3d& Q, const McStats& mc) {
  Agreement a;
  for (int i = 0; i < 3; ++i) {
    a.worst_sd_ratio_err = std::max(a.worst_sd_ratio_err,
                                    std::abs(std::sqrt(Q(i, i) / mc.cov(i, i)) - 1.0));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Q);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = es.eigenvectors().col(i);
    const double mc_var = e.dot(mc.cov * e);
    a.worst_sd_ratio_err = std::max(a.worst_sd_ratio_err,
                                    std::abs(std::sqrt(es.eigenvalues()[i] / mc_var) - 1.0));
  }
  a.mean_err = (z - mc.mean).norm() / std::sqrt(es.eigenvalues().maxCoeff());
  return a;
}

struct McSummary {
  int geometries = 0, ut_fail = 0, fo_fail = 0, fallback = 0;
  long invalid_samples = 0;
  double ut_worst_sd = 0, ut_worst_mean = 0, fo_worst_sd = 0, fo_worst_mean = 0;
};

/// Runs `n` random geometries with the person filling [r_min, r_max] of the ROI height;
/// reports every geometry where the unscented measurement misses the Monte-Carlo
/// (sd within 10 %, mean within 5 % of the largest sd) when `strict`.
McSummary run_monte_carlo(uint64_t seed, int n, ScenarioOptions opt, bool strict,
                          const char* label) {
  std::mt19937_64 rng(seed);
  const PersonHeightPrior hp;  // 1.69 +- 0.10 m
  McSummary sum;
  for (int g = 0; g < n; ++g) {
    const Scenario s = random_scenario(rng, opt);
    auto ut = box_to_world(s.box, s.ev, s.K, s.mount, s.robot, hp);
    EXPECT_TRUE(ut.ok()) << "geometry " << g << ": " << ut.status().to_string();
    auto fo = box_to_world(s.box, s.ev, s.K, s.mount, s.robot, hp,
                           {Propagation::kFirstOrder, MeasurementMean::kPropagated});
    EXPECT_TRUE(fo.ok()) << fo.status().to_string();
    if (!ut.ok() || !fo.ok()) continue;
    ++sum.geometries;
    if (ut->propagation_used != Propagation::kUnscented) ++sum.fallback;
    const McStats mc = monte_carlo(s, hp, rng);
    sum.invalid_samples += mc.failed;
    const Agreement a = compare(ut->z, ut->Q, mc);
    const Agreement b = compare(fo->z, fo->Q, mc);
    sum.ut_worst_sd = std::max(sum.ut_worst_sd, a.worst_sd_ratio_err);
    sum.ut_worst_mean = std::max(sum.ut_worst_mean, a.mean_err);
    sum.fo_worst_sd = std::max(sum.fo_worst_sd, b.worst_sd_ratio_err);
    sum.fo_worst_mean = std::max(sum.fo_worst_mean, b.mean_err);
    const bool ut_ok = a.worst_sd_ratio_err <= 0.10 && a.mean_err <= 0.05;
    const bool fo_ok = b.worst_sd_ratio_err <= 0.10 && b.mean_err <= 0.05;
    sum.ut_fail += !ut_ok;
    sum.fo_fail += !fo_ok;
    if (strict && !ut_ok) {
      ADD_FAILURE() << "geometry " << g << ": distance " << s.distance << " m, pitch "
                    << s.camera_pitch * 180 / M_PI << " deg, box h " << s.box.height()
                    << " px, ROI h " << s.roi_height << " px: sd err " << a.worst_sd_ratio_err
                    << ", mean err " << a.mean_err;
    }
  }
  std::printf("[ box_to_world MC ] %s: %d geometries x %d samples\n"
              "    unscented:   worst sd err %.3f, worst mean err %.3f (of largest sd), %d of %d "
              "outside 10 %%/5 %%, %d fell back to first order\n"
              "    first order: worst sd err %.3f, worst mean err %.3f, %d of %d outside\n"
              "    Monte-Carlo samples without a solution: %ld\n",
              label, sum.geometries, kSamples, sum.ut_worst_sd, sum.ut_worst_mean,
              sum.ut_fail, sum.geometries, sum.fallback, sum.fo_worst_sd, sum.fo_worst_mean,
              sum.fo_fail, sum.geometries, sum.invalid_samples);
  return sum;
}

// Where a box's vertical extent carries depth information: the person fills half the
// ROI height or more (the regime the active ROI produces; bottom - top is then <= 15 %
// uncertain), the line of sight is >= 10 deg from the vertical and the imaged person is
// slanted <= 45 deg (not pointing at a nadir vanishing point inside the image). Camera
// pitch 0-80 deg, distance 3-60 m, the person anywhere up to the image corners, random
// pose covariances (up to 0.3 m, 2 deg), a third with an uncertain mount. Every geometry
// must agree.
ScenarioOptions informative_regime() {
  ScenarioOptions o;
  o.min_rel_size = 0.5;
  o.max_rel_size = 1.0;
  o.min_view_from_vertical_deg = 10;
  o.max_image_slant_deg = 45;
  return o;
}

TEST(BoxToWorld, MonteCarloAgreesWithUnscentedOnThousandGeometries) {
  const McSummary s = run_monte_carlo(2024, kGeometries, informative_regime(), /*strict=*/true,
                                      "person/ROI 0.5-1, view >= 10 deg from vertical, slant <= 45 deg");
  EXPECT_EQ(s.geometries, kGeometries);
  EXPECT_EQ(s.ut_fail, 0);
  EXPECT_EQ(s.fallback, 0);
  // The Monte-Carlo draws are (practically) all valid: the Gaussian has no mass where the
  // solve fails, so the comparison is between two well-defined covariances.
  EXPECT_LE(s.invalid_samples, long(kGeometries) * kSamples / 1000000);
  // First order is measurably worse in the same regime (the reason for the default).
  EXPECT_GT(s.fo_fail, s.ut_fail);
}

// Documented, not hidden: a person filling only 30-50 % of the ROI makes bottom - top
// 15-26 % uncertain; depth ~ 1/(bottom - top) is then heavy-tailed (its variance is
// infinite in theory: the Gaussian edges put mass at bottom <= top) and a 20000-sample
// covariance is dominated by a few extreme draws. We record how often the unscented
// covariance still lands within 10 % and require it to be the better of the two.
TEST(BoxToWorld, MonteCarloHeavyTailRegimeIsReported) {
  ScenarioOptions o = informative_regime();
  o.min_rel_size = 0.3;
  o.max_rel_size = 0.5;
  const McSummary s = run_monte_carlo(99, 200, o, /*strict=*/false, "person/ROI 0.3-0.5 (heavy tail)");
  EXPECT_LT(s.ut_fail, s.fo_fail);
  EXPECT_LT(s.ut_worst_mean, s.fo_worst_mean);
}

// Also reported: near-degenerate views (line of sight < 10 deg from the vertical, or the
// imaged person slanted > 45 deg towards a nadir vanishing point in a steep view). There
// the box height says little about depth, attitude noise moves the vanishing point across
// the person, and sigma points may cross into "no solution" (then first order is used
// and flagged).
TEST(BoxToWorld, MonteCarloDegenerateViewsAreReported) {
  ScenarioOptions o;
  o.min_rel_size = 0.5;
  o.min_camera_pitch_deg = 60;
  std::mt19937_64 pick(5);
  // Keep only degenerate draws.
  int kept = 0, ut_fail = 0, fo_fail = 0, fallback = 0;
  const PersonHeightPrior hp;
  while (kept < 60) {
    const Scenario s = random_scenario(pick, o);
    if (s.view_from_vertical >= deg(10) && s.image_slant <= deg(45)) continue;
    auto ut = box_to_world(s.box, s.ev, s.K, s.mount, s.robot, hp);
    auto fo = box_to_world(s.box, s.ev, s.K, s.mount, s.robot, hp, {Propagation::kFirstOrder, MeasurementMean::kPropagated});
    if (!ut.ok() || !fo.ok()) continue;
    ++kept;
    fallback += ut->propagation_used != Propagation::kUnscented;
    const McStats mc = monte_carlo(s, hp, pick);
    const Agreement a = compare(ut->z, ut->Q, mc), b = compare(fo->z, fo->Q, mc);
    ut_fail += a.worst_sd_ratio_err > 0.1 || a.mean_err > 0.05;
    fo_fail += b.worst_sd_ratio_err > 0.1 || b.mean_err > 0.05;
  }
  std::printf("[ box_to_world MC ] degenerate views: %d geometries, unscented outside 10 %%/5 %%: %d "
              "(%d fell back to first order), first order outside: %d\n", kept, ut_fail, fallback, fo_fail);
  EXPECT_LE(ut_fail, fo_fail);
}

TEST(BoxToWorld, NoNaNAnywhereInTheImage) {
  // A grid of boxes up to the image corners, camera pitch 0..80 deg, both cameras.
  int solved = 0, rejected = 0;
  for (bool distorted : {false, true}) {
    const CameraIntrinsics K = test_camera(distorted);
    for (double pitch_deg = 0; pitch_deg <= 80; pitch_deg += 10) {
      const CameraMount mount = CameraMount::pitched_down(deg(pitch_deg), {0.18, 0, -0.07});
      PoseWithCovariance robot;
      robot.pose.position = {0, 0, 8};
      robot.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-4, 1e-4, 1e-4;
      for (double h : {12.0, 60.0, 300.0}) {
        for (double u = 0; u <= K.width - 1; u += (K.width - 1) / 16.0) {
          for (double v = 0; v + h <= K.height - 1; v += (K.height - 1 - h) / 10.0) {
            BoundingBox box{v, v + h, std::max(0.0, u - 0.2 * h), std::min(K.width - 1.0, u + 0.2 * h)};
            const EdgeVariances ev = edge_variances(
                box, ImageRect{0, 0, double(K.width), double(K.height)}, EdgeNoiseModel{0.0014 / 25, 0.0045 / 25, 0.0039 / 25, 0.0035 / 25, -1});
            for (auto prop : {Propagation::kUnscented, Propagation::kFirstOrder}) {
              auto m = box_to_world(box, ev, K, mount, robot, {}, {prop, MeasurementMean::kPropagated});
              if (m) {
                ++solved;
                ASSERT_TRUE(m->z.allFinite() && m->Q.allFinite());
                Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m->Q);
                ASSERT_GT(es.eigenvalues().minCoeff(), 0.0);
                ASSERT_GT(m->depth, 0.0);
              } else {
                ++rejected;
                ASSERT_EQ(m.status().code(), StatusCode::kInvalidArgument);
                ASSERT_FALSE(m.status().message().empty());
              }
              if (pitch_deg <= 60) {
                // Up to 60 deg the nadir vanishing point is below the image: every
                // upright box has a solution.
                ASSERT_TRUE(m.ok()) << m.status().to_string();
              }
            }
          }
        }
      }
    }
  }
  std::printf("[ no-NaN sweep ] %d solved, %d rejected with a status\n", solved, rejected);
  EXPECT_GT(solved, 5000);
}

TEST(BoxToWorld, RejectsBadInput) {
  const CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  const CameraMount mount = CameraMount::reference();
  PoseWithCovariance robot;
  robot.pose.position = {0, 0, 8};
  robot.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-4, 1e-4, 1e-4;
  const BoundingBox good{500, 640, 1000, 1040};
  const EdgeVariances ev{4, 9, 4, 4};
  ASSERT_TRUE(box_to_world(good, ev, K, mount, robot).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto expect_invalid = [&](const Result<WorldMeasurement>& r, const char* what) {
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << what;
    EXPECT_FALSE(r.status().message().empty());
    std::printf("  %-22s -> %s\n", what, r.status().to_string().c_str());
  };
  BoundingBox b = good;
  b.top = nan;
  expect_invalid(box_to_world(b, ev, K, mount, robot), "NaN edge");
  b = good;
  b.right = inf;
  expect_invalid(box_to_world(b, ev, K, mount, robot), "inf edge");
  b = good;
  b.bottom = b.top;
  expect_invalid(box_to_world(b, ev, K, mount, robot), "zero-height box");
  b = good;
  b.bottom = b.top - 10;
  expect_invalid(box_to_world(b, ev, K, mount, robot), "negative-height box");
  b = good;
  b.left = 2100;
  b.right = 2150;
  expect_invalid(box_to_world(b, ev, K, mount, robot), "box outside image");
  b = good;
  b.top = -40;
  expect_invalid(box_to_world(b, ev, K, mount, robot), "box above image");
  EdgeVariances bad_ev = ev;
  bad_ev.left = -1;
  expect_invalid(box_to_world(good, bad_ev, K, mount, robot), "negative variance");
  PoseWithCovariance r = robot;
  r.covariance(0, 0) = -0.1;
  expect_invalid(box_to_world(good, ev, K, mount, r), "negative pose variance");
  r = robot;
  r.covariance(0, 1) = 1.0;  // |corr| > 1 and asymmetric
  expect_invalid(box_to_world(good, ev, K, mount, r), "asymmetric pose cov");
  r.covariance(1, 0) = 1.0;
  expect_invalid(box_to_world(good, ev, K, mount, r), "indefinite pose cov");
  r = robot;
  r.pose.rpy[2] = nan;
  expect_invalid(box_to_world(good, ev, K, mount, r), "NaN yaw");
  CameraMount bad_mount = mount;
  bad_mount.covariance = Matrix6d::Identity() * -1e-4;
  expect_invalid(box_to_world(good, ev, K, bad_mount, robot), "non-PSD mount cov");
  bad_mount = mount;
  bad_mount.R_BC(0, 0) += 0.1;
  expect_invalid(box_to_world(good, ev, K, bad_mount, robot), "mount not a rotation");
  CameraIntrinsics bad_K = K;
  bad_K.fx = 0;
  expect_invalid(box_to_world(good, ev, bad_K, mount, robot), "fx = 0");
  expect_invalid(box_to_world(good, ev, K, mount, robot, {-1.0, 0.1}), "negative height prior");
  // Behind the camera: upside down (roll 180 deg), an upright person appears inverted, so
  // the head ray (box top) points below the feet ray and they meet only behind.
  PoseWithCovariance flipped = robot;
  flipped.pose.rpy[0] = M_PI;
  expect_invalid(box_to_world(good, ev, K, CameraMount::pitched_down(0, Eigen::Vector3d::Zero()), flipped),
                 "upside down (behind)");
  // Steep view past the nadir vanishing point: box top would be the feet.
  CameraMount steep = CameraMount::pitched_down(deg(80), Eigen::Vector3d::Zero());
  BoundingBox low{1000, 1080, 1000, 1040};
  expect_invalid(box_to_world(low, ev, K, steep, robot), "inverted (past nadir)");
}

TEST(BoxToWorld, EdgeVariancesFromRoiAndTruncation) {
  const ImageRect roi{100, 200, 400, 300};
  const BoundingBox inside{250, 450, 200, 260};
  EdgeVariances v = edge_variances(inside, roi);
  EXPECT_DOUBLE_EQ(v.top, 0.0014 * 300 * 300);
  EXPECT_DOUBLE_EQ(v.bottom, 0.0045 * 300 * 300);
  EXPECT_DOUBLE_EQ(v.left, 0.0039 * 400 * 400);
  EXPECT_DOUBLE_EQ(v.right, 0.0035 * 400 * 400);
  EXPECT_FALSE(v.top_truncated || v.bottom_truncated || v.left_truncated || v.right_truncated);
  // A person-relative term adds (box side)^2 times its factor; truncated edges keep (ROI side)^2 / 4.
  EdgeNoiseModel person_relative;
  person_relative.box_rel_var_top = 0.002;
  person_relative.box_rel_var_right = 0.01;
  v = edge_variances(inside, roi, person_relative);
  EXPECT_DOUBLE_EQ(v.top, 0.0014 * 300 * 300 + 0.002 * 200 * 200);
  EXPECT_DOUBLE_EQ(v.bottom, 0.0045 * 300 * 300);
  EXPECT_DOUBLE_EQ(v.right, 0.0035 * 400 * 400 + 0.01 * 60 * 60);
  const BoundingBox cut{200.5, 500, 100, 260};  // touches the top and left borders
  v = edge_variances(cut, roi);
  EXPECT_TRUE(v.top_truncated && v.bottom_truncated && v.left_truncated);
  EXPECT_FALSE(v.right_truncated);
  EXPECT_DOUBLE_EQ(v.top, 300.0 * 300 / 4);
  EXPECT_DOUBLE_EQ(v.left, 400.0 * 400 / 4);
  // A truncated top edge cannot be pushed through sigma points (they cross the bottom):
  // the measurement falls back to first order, with a huge depth variance.
  const CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  PoseWithCovariance robot;
  robot.pose.position = {0, 0, 8};
  const BoundingBox box{200.5, 420, 220, 260};
  v = edge_variances(box, roi);
  EXPECT_TRUE(v.top_truncated && !v.bottom_truncated);
  auto m = box_to_world(box, v, K, CameraMount::reference(), robot);
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  EXPECT_EQ(m->propagation_used, Propagation::kFirstOrder);
  EXPECT_GT(m->Q.trace(), 10.0);
  BoxToWorldOptions strict;
  strict.allow_first_order_fallback = false;
  auto r = box_to_world(box, v, K, CameraMount::reference(), robot, {}, strict);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mcdt::testing
