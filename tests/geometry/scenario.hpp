#pragma once
// Random camera/person geometries for the Monte-Carlo tests (seeded, deterministic).

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <Eigen/Core>

#include "mcdt/geometry/box_measurement.hpp"
#include "mcdt/geometry/frames.hpp"
#include "mcdt/geometry/pinhole.hpp"

namespace mcdt::testing {

using namespace mcdt::geometry;

inline double deg(double d) { return d * M_PI / 180.0; }

/// Reference simulated camera, or (distorted = true) a real-camera-like calibration.
inline CameraIntrinsics test_camera(bool distorted) {
  CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  if (distorted) {
    K.fx = 1486.0;
    K.fy = 1483.0;
    K.cx = 1012.3;
    K.cy = 550.1;
    K.k1 = -0.12;
    K.k2 = 0.19;
    K.p1 = 0.0008;
    K.p2 = -0.0005;
    K.k3 = -0.02;
  }
  return K;
}

/// A random SPD matrix D C D with standard deviations `sd` and random correlations.
template <int N>
Eigen::Matrix<double, N, N> random_covariance(std::mt19937_64& rng,
                                              const Eigen::Matrix<double, N, 1>& sd) {
  std::normal_distribution<double> n01;
  Eigen::Matrix<double, N, N> A;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A(i, j) = n01(rng);
  Eigen::Matrix<double, N, N> C = A * A.transpose() + double(N) * Eigen::Matrix<double, N, N>::Identity();
  const Eigen::Matrix<double, N, 1> d = C.diagonal().cwiseSqrt().cwiseInverse();
  C = d.asDiagonal() * C * d.asDiagonal();  // correlation matrix
  return sd.asDiagonal() * C * sd.asDiagonal();
}

/// Samples x ~ N(0, C) through a fixed square root.
template <int N>
struct GaussianSampler {
  Eigen::Matrix<double, N, N> L;
  explicit GaussianSampler(const Eigen::Matrix<double, N, N>& C) {
    Eigen::LLT<Eigen::Matrix<double, N, N>> llt(C);
    L = (llt.info() == Eigen::Success) ? Eigen::Matrix<double, N, N>(llt.matrixL())
                                       : Eigen::Matrix<double, N, N>::Zero();
  }
  Eigen::Matrix<double, N, 1> operator()(std::mt19937_64& rng) const {
    std::normal_distribution<double> n01;
    Eigen::Matrix<double, N, 1> z;
    for (int i = 0; i < N; ++i) z[i] = n01(rng);
    return L * z;
  }
};

struct Scenario {
  CameraIntrinsics K;
  CameraMount mount;
  PoseWithCovariance robot;
  Eigen::Vector3d P;  // true centroid
  double H = 1.69;
  BoundingBox box;
  double roi_height = 0, roi_width = 0;
  EdgeVariances ev;
  double distance = 0;
  double camera_pitch = 0;
  double view_from_vertical = 0;  // angle between the line of sight and the vertical, rad
  double image_slant = 0;  // angle of the imaged head->feet segment from the image vertical, rad
};

struct ScenarioOptions {
  double min_distance = 3, max_distance = 60;
  double max_camera_pitch_deg = 80;
  double min_rel_size = 0.3;  // person height / ROI height
  double max_rel_size = 1.0;
  double min_box_px = 10;
  double person_width = 0.45;
  bool mount_uncertain_sometimes = true;
  double min_view_from_vertical_deg = 0;
  double max_image_slant_deg = 90;
  double min_camera_pitch_deg = 0;
};

/// Makes the box that the measurement model maps back to P exactly: top = v(head),
/// bottom = v(feet), centre column = u(P).
inline bool box_for(const CameraIntrinsics& K, const Pose& pose, const CameraMount& mount,
                    const Eigen::Vector3d& P, double H, double width_m, BoundingBox* box,
                    double* depth = nullptr) {
  const Eigen::Vector3d half(0, 0, 0.5 * H);
  auto h = project_world_point(K, pose, mount, P + half);
  auto f = project_world_point(K, pose, mount, P - half);
  auto c = project_world_point(K, pose, mount, P);
  if (!h || !f || !c) return false;
  const double w = K.fx * width_m / c->point_camera.z();
  *box = {h->pixel.y(), f->pixel.y(), c->pixel.x() - 0.5 * w, c->pixel.x() + 0.5 * w};
  if (depth) *depth = c->point_camera.z();
  return true;
}

inline Scenario random_scenario(std::mt19937_64& rng, const ScenarioOptions& o = {}) {
  std::uniform_real_distribution<double> U(0, 1);
  for (;;) {
    Scenario s;
    s.K = test_camera(U(rng) < 0.5);
    s.camera_pitch = deg(o.min_camera_pitch_deg + (o.max_camera_pitch_deg - o.min_camera_pitch_deg) * U(rng));
    s.mount = CameraMount::pitched_down(s.camera_pitch, {0.18, 0, -0.07});
    s.robot.pose.position = {20 * (U(rng) - 0.5), 20 * (U(rng) - 0.5), 1 + 30 * U(rng)};
    s.robot.pose.rpy = {deg(6) * (U(rng) - 0.5), deg(6) * (U(rng) - 0.5), 2 * M_PI * U(rng)};
    Vector6d sd;
    sd << 0.3 * U(rng), 0.3 * U(rng), 0.2 * U(rng), deg(2) * U(rng), deg(2) * U(rng), deg(2) * U(rng);
    s.robot.covariance = random_covariance<6>(rng, sd);
    if (o.mount_uncertain_sometimes && U(rng) < 0.33) {
      Vector6d msd;
      msd << 0.01, 0.01, 0.01, deg(0.5), deg(0.5), deg(0.5);
      s.mount.covariance = random_covariance<6>(rng, msd);
    }
    // Person centre anywhere in the image, up to the corners.
    const Eigen::Vector2d uv(-0.5 + (s.K.width) * U(rng), -0.5 + (s.K.height) * U(rng));
    auto ray = pixel_to_world_ray(s.K, s.robot.pose, s.mount, uv);
    if (!ray) continue;
    s.distance = o.min_distance + (o.max_distance - o.min_distance) * U(rng);
    const Eigen::Vector3d C = camera_in_world(s.robot.pose, s.mount).t;
    s.P = C + s.distance * (*ray);
    s.H = 1.69;
    const Eigen::Vector3d los = s.P - C;
    s.view_from_vertical = std::atan2(los.head<2>().norm(), std::abs(los.z()));
    if (s.view_from_vertical < deg(o.min_view_from_vertical_deg)) continue;
    if (!box_for(s.K, s.robot.pose, s.mount, s.P, s.H, o.person_width, &s.box)) continue;
    {
      const Eigen::Vector3d half(0, 0, 0.5 * s.H);
      const Eigen::Vector2d h = project_world_point(s.K, s.robot.pose, s.mount, s.P + half)->pixel;
      const Eigen::Vector2d f = project_world_point(s.K, s.robot.pose, s.mount, s.P - half)->pixel;
      s.image_slant = std::atan2(std::abs(f.x() - h.x()), f.y() - h.y());
      if (s.image_slant > deg(o.max_image_slant_deg)) continue;
    }
    const BoundingBox& b = s.box;
    if (!(b.height() >= o.min_box_px)) continue;  // also rejects head-below-feet views
    if (b.left < 0 || b.top < 0 || b.right > s.K.width - 1 || b.bottom > s.K.height - 1) continue;
    const double r = o.min_rel_size + (o.max_rel_size - o.min_rel_size) * U(rng);
    s.roi_height = std::min(b.height() / r, double(s.K.height));
    s.roi_width = std::min(s.roi_height * 4.0 / 3.0, double(s.K.width));
    const EdgeNoiseModel m;
    s.ev.top = m.rel_var_top * s.roi_height * s.roi_height;
    s.ev.bottom = m.rel_var_bottom * s.roi_height * s.roi_height;
    s.ev.left = m.rel_var_left * s.roi_width * s.roi_width;
    s.ev.right = m.rel_var_right * s.roi_width * s.roi_width;
    return s;
  }
}

}  // namespace mcdt::testing
