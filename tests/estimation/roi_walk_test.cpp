// Closed loop: a person walks (decelerating model with its process noise), two robots
// follow at 8 m / 8 m altitude with 45 deg cameras, detect on the active ROI with the
// paper's box noise relative to that ROI, turn boxes into world measurements, fuse them
// in an EKF and compute the next ROI at k = 3. The ROI must contain the true person box
// in >= 99 % of the frames.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "mcdt/estimation/decelerating_model.hpp"
#include "mcdt/estimation/oos_filter.hpp"
#include "mcdt/geometry/active_roi.hpp"
#include "mcdt/geometry/box_measurement.hpp"
#include "mcdt/geometry/pinhole.hpp"

namespace mcdt {
namespace {

using namespace geometry;
using namespace estimation;

struct WalkStats {
  int frames = 0, contained = 0, whole_image = 0, no_detection = 0, out_of_image = 0;
  int measurement_errors = 0;
};

/// The true box of a person of height H at P (top = head, bottom = feet, centre column,
/// 0.45 m wide).
bool true_box(const CameraIntrinsics& K, const Pose& pose, const CameraMount& mount,
              const Eigen::Vector3d& P, double H, BoundingBox* b) {
  const Eigen::Vector3d half(0, 0, 0.5 * H);
  auto h = project_world_point(K, pose, mount, P + half);
  auto f = project_world_point(K, pose, mount, P - half);
  auto c = project_world_point(K, pose, mount, P);
  if (!h || !f || !c) return false;
  const double w = K.fx * 0.45 / c->point_camera.z();
  const double u0 = std::min({h->pixel.x(), f->pixel.x()}), u1 = std::max({h->pixel.x(), f->pixel.x()});
  *b = {h->pixel.y(), f->pixel.y(), std::min(u0, c->pixel.x()) - 0.5 * w, std::max(u1, c->pixel.x()) + 0.5 * w};
  return true;
}

WalkStats walk(uint64_t seed, double k_sigma, double duration) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> U(0, 1);
  const CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  const CameraMount mount = CameraMount::reference();
  const PersonHeightPrior prior;  // 1.69 +- 0.10
  const double H = prior.mean + prior.stddev * n01(rng);
  const ExponentialDecelerationModel model;
  // Truth: the walking person, integrated in 5 ms steps of the continuous model with a
  // calmer vertical axis than the filter assumes (people do not bob 0.3 m/s).
  Vector6d x = Vector6d::Zero();
  x.head<3>() << 0, 0, 0.5 * H;
  x.segment<2>(3) << 0.8 * n01(rng), 0.8 * n01(rng);
  const Eigen::Vector3d q_truth(0.5, 0.5, 0.005);
  // Self-pose noise the robots report (and suffer).
  Matrix6d pose_cov = Matrix6d::Zero();
  pose_cov.diagonal() << 0.06, 0.06, 0.01, std::pow(0.5 * M_PI / 180, 2), std::pow(0.5 * M_PI / 180, 2),
      std::pow(1.0 * M_PI / 180, 2);
  const Eigen::LLT<Matrix6d> pose_llt(pose_cov);
  const EdgeNoiseModel noise;
  double bearing[2] = {M_PI, M_PI / 2};  // robots west and north of the person
  ImageRect roi[2] = {ImageRect::whole_image(K.width, K.height), ImageRect::whole_image(K.width, K.height)};
  std::optional<OutOfSequenceFilter> filter;
  WalkStats st;
  double t = 0;
  const double h = 0.005;
  int frame = 0;
  Eigen::Vector3d target = x.head<3>();  // the flights start with the person in view
  for (double t_det = 0.25; t_det <= duration; t_det += 0.125, ++frame) {
    while (t + 0.5 * h < t_det) {
      for (int i = 0; i < 3; ++i) {
        const double dw = std::sqrt(q_truth[i] * h) * n01(rng);
        x[i] += x[3 + i] * h + 0.5 * dw * h;
        x[3 + i] += -model.lambda() * x[3 + i] * h + dw;
      }
      t += h;
    }
    const int r = frame % 2;  // robots alternate, each at 4 Hz
    // The robot keeps 8 m horizontal distance and 8 m altitude to the estimate and yaws to
    // it, but only follows a track whose covariance says it is trustworthy (position sd
    // below 1.5 m); otherwise it holds on the last trusted target (METHOD.md pitfalls).
    if (filter && filter->latest().covariance.topLeftCorner<3, 3>().trace() < 3 * 1.5 * 1.5) {
      target = filter->latest().mean.head<3>();
    }
    bearing[r] += 0.02;  // slow orbit
    Pose truth_pose;
    truth_pose.position = target + Eigen::Vector3d(8 * std::cos(bearing[r]), 8 * std::sin(bearing[r]), 0);
    truth_pose.position.z() = 8.0;
    truth_pose.rpy = {0.03 * n01(rng), 0.03 * n01(rng),
                      std::atan2(target.y() - truth_pose.position.y(), target.x() - truth_pose.position.x())};
    // The pose the robot believes it has: truth + N(0, pose_cov).
    Eigen::Matrix<double, 6, 1> e;
    for (int i = 0; i < 6; ++i) e[i] = n01(rng);
    const Vector6d de = pose_llt.matrixL() * e;
    PoseWithCovariance believed;
    believed.pose.position = truth_pose.position + de.head<3>();
    believed.pose.rpy = truth_pose.rpy + de.tail<3>();
    believed.covariance = pose_cov;
    // The ROI for this frame, from the estimate predicted to the capture time.
    if (filter) {
      auto pred = filter->predicted(t_det);
      EXPECT_TRUE(pred.ok());
      ActiveRoiOptions o;
      o.k_sigma = k_sigma;
      auto a = compute_active_roi(K, believed, mount, pred->mean.head<3>(),
                                  pred->covariance.topLeftCorner<3, 3>(), o);
      EXPECT_TRUE(a.ok()) << a.status().to_string();
      roi[r] = a->rect;
      st.whole_image += a->use_whole_image();
    }
    BoundingBox tb;
    if (!true_box(K, truth_pose, mount, x.head<3>(), H, &tb) || tb.left < 0 || tb.top < 0 ||
        tb.right > K.width || tb.bottom > K.height) {
      ++st.out_of_image;
      continue;
    }
    ++st.frames;
    st.contained += roi[r].contains(tb);
    // Detection inside the ROI: the true box plus edge noise relative to the ROI, cut at
    // the ROI border (a truncated edge).
    const ImageRect& R = roi[r];
    BoundingBox det{tb.top + std::sqrt(noise.rel_var_top) * R.height * n01(rng),
                    tb.bottom + std::sqrt(noise.rel_var_bottom) * R.height * n01(rng),
                    tb.left + std::sqrt(noise.rel_var_left) * R.width * n01(rng),
                    tb.right + std::sqrt(noise.rel_var_right) * R.width * n01(rng)};
    det.top = std::clamp(det.top, R.top(), R.bottom());
    det.bottom = std::clamp(det.bottom, R.top(), R.bottom());
    det.left = std::clamp(det.left, R.left(), R.right());
    det.right = std::clamp(det.right, R.left(), R.right());
    // A detector reports a proper box: the paper's left/right noise (relative to the ROI
    // width) can exceed a narrow person's width, so keep the centre column and 1 px.
    if (det.right < det.left + 1) {
      const double c = 0.5 * (det.left + det.right);
      det.left = c - 0.5;
      det.right = c + 0.5;
    }
    if (det.height() < 0.1 * R.height) {  // too small in the ROI: not detected
      ++st.no_detection;
      continue;
    }
    const EdgeVariances ev = edge_variances(det, R, noise);
    auto m = box_to_world(det, ev, K, mount, believed, prior);
    if (!m) {
      ++st.measurement_errors;
      continue;
    }
    if (!filter) {
      PersonState s0 = model.initial_state(m->z, t_det);
      s0.covariance.topLeftCorner<3, 3>() = m->Q + Eigen::Matrix3d::Identity();  // humble start
      filter.emplace(model, s0);
      continue;
    }
    PositionMeasurement pm{t_det, m->z, m->Q, r};
    EXPECT_TRUE(filter->insert(pm).ok());
  }
  return st;
}

TEST(ActiveRoiWalk, ContainsTheTruePersonInAtLeast99PercentOfFrames) {
  WalkStats total;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const WalkStats s = walk(seed, 3.0, 60.0);
    total.frames += s.frames;
    total.contained += s.contained;
    total.whole_image += s.whole_image;
    total.no_detection += s.no_detection;
    total.out_of_image += s.out_of_image;
    total.measurement_errors += s.measurement_errors;
  }
  const double frac = double(total.contained) / total.frames;
  std::printf("[ ROI walk k=3 ] 20 runs x 60 s, 2 robots at 4 Hz: %d frames, ROI contains the "
              "true box in %.2f %%; whole-image fall-backs %d, missed detections %d, person "
              "outside the image %d, measurement errors %d\n", total.frames, 100 * frac,
              total.whole_image, total.no_detection, total.out_of_image, total.measurement_errors);
  EXPECT_GE(frac, 0.99);
  EXPECT_EQ(total.measurement_errors, 0);
  // k = 1 (what the reference launch effectively used) misses far more often.
  WalkStats k1;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const WalkStats s = walk(seed, 1.0, 60.0);
    k1.frames += s.frames;
    k1.contained += s.contained;
  }
  const double frac1 = double(k1.contained) / k1.frames;
  std::printf("[ ROI walk k=1 ] contains the true box in %.2f %% of %d frames\n", 100 * frac1, k1.frames);
  EXPECT_LT(frac1, frac);
}

}  // namespace
}  // namespace mcdt
