#include "mcdt/geometry/back_projection.hpp"

#include <cmath>

#include "geometry/detail/psd_sqrt.hpp"
#include "geometry/detail/quick_checks.hpp"
#include "mcdt/estimation/covariance.hpp"
#include "mcdt/geometry/pinhole.hpp"

namespace mcdt::geometry {

double PixelGaussian::sigma_u() const { return std::sqrt(std::max(0.0, covariance(0, 0))); }
double PixelGaussian::sigma_v() const { return std::sqrt(std::max(0.0, covariance(1, 1))); }

namespace {

Status check_inputs(const CameraIntrinsics& K, const PoseWithCovariance& robot,
                    const CameraMount& mount, const Eigen::Vector3d& point,
                    const Eigen::Matrix3d& point_cov) {
  MCDT_RETURN_IF_ERROR(detail::quick_check_intrinsics(K));
  MCDT_RETURN_IF_ERROR(validate_pose(robot));
  MCDT_RETURN_IF_ERROR(mount.validate());
  if (!point.allFinite()) return InvalidArgument("back_project: the point has a NaN/inf entry");
  return estimation::check_covariance(point_cov, "back_project: point covariance");
}

PixelGaussian propagate(const WorldProjection& p, const ProjectionJacobians& J,
                        const PoseWithCovariance& robot, const CameraMount& mount,
                        const Eigen::Matrix3d& point_cov) {
  PixelGaussian g;
  g.mean = p.pixel;
  g.depth = p.point_camera.z();
  Eigen::Matrix2d S = J.d_point * point_cov * J.d_point.transpose() +
                      J.d_pose * robot.covariance * J.d_pose.transpose();
  if (mount.covariance) S += J.d_mount * (*mount.covariance) * J.d_mount.transpose();
  g.covariance = 0.5 * (S + S.transpose());
  g.propagation_used = Propagation::kFirstOrder;
  return g;
}

/// Per-axis sigma points (weights 2/3, 1/6, 1/6 at 0, +-sqrt(3) sd) over the point (3),
/// pose (6) and mount (6) inputs; false if a sigma point is not in front of the camera.
bool propagate_unscented(const CameraIntrinsics& K, const PoseWithCovariance& robot,
                         const CameraMount& mount, const Eigen::Vector3d& X,
                         const Eigen::Matrix3d& C, const WorldProjection& p0, PixelGaussian* g) {
  const double k = std::sqrt(3.0);
  Eigen::Vector2d mean = p0.pixel;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  auto axis = [&](const Eigen::Vector2d& fp, const Eigen::Vector2d& fm) {
    const Eigen::Vector2d dp = fp - p0.pixel, dm = fm - p0.pixel;
    const Eigen::Vector2d b = (dp + dm) / 6.0;
    mean += b;
    cov += (dp - b) * (dp - b).transpose() / 6.0 + (dm - b) * (dm - b).transpose() / 6.0 +
           (2.0 / 3.0) * b * b.transpose();
  };
  const Eigen::Matrix3d Lx = detail::psd_sqrt<3>(C);
  for (int i = 0; i < 3; ++i) {
    if (Lx.col(i).isZero(0)) continue;
    auto a = project_world_point(K, robot.pose, mount, X + k * Lx.col(i));
    auto b = project_world_point(K, robot.pose, mount, X - k * Lx.col(i));
    if (!a || !b) return false;
    axis(a->pixel, b->pixel);
  }
  const Matrix6d Lp = detail::psd_sqrt<6>(robot.covariance);
  for (int i = 0; i < 6; ++i) {
    if (Lp.col(i).isZero(0)) continue;
    Pose pa = robot.pose, pb = robot.pose;
    pa.position += k * Lp.col(i).head<3>();
    pa.rpy += k * Lp.col(i).tail<3>();
    pb.position -= k * Lp.col(i).head<3>();
    pb.rpy -= k * Lp.col(i).tail<3>();
    auto a = project_world_point(K, pa, mount, X);
    auto b = project_world_point(K, pb, mount, X);
    if (!a || !b) return false;
    axis(a->pixel, b->pixel);
  }
  if (mount.covariance) {
    const Matrix6d Lm = detail::psd_sqrt<6>(*mount.covariance);
    for (int i = 0; i < 6; ++i) {
      if (Lm.col(i).isZero(0)) continue;
      CameraMount ma = mount, mb = mount;
      ma.t_BC += k * Lm.col(i).head<3>();
      mb.t_BC -= k * Lm.col(i).head<3>();
      ma.R_BC = rotation_from_vector(k * Lm.col(i).tail<3>()) * mount.R_BC;
      mb.R_BC = rotation_from_vector(-k * Lm.col(i).tail<3>()) * mount.R_BC;
      auto a = project_world_point(K, robot.pose, ma, X);
      auto b = project_world_point(K, robot.pose, mb, X);
      if (!a || !b) return false;
      axis(a->pixel, b->pixel);
    }
  }
  g->mean = mean;
  g->covariance = 0.5 * (cov + cov.transpose());
  g->depth = p0.point_camera.z();
  g->propagation_used = Propagation::kUnscented;
  return true;
}

Result<PixelGaussian> project_one(const CameraIntrinsics& K, const PoseWithCovariance& robot,
                                  const CameraMount& mount, const Eigen::Vector3d& X,
                                  const Eigen::Matrix3d& C, Propagation prop) {
  ProjectionJacobians J;
  auto p = project_world_point(K, robot.pose, mount, X, &J);
  if (!p) return p.status();
  PixelGaussian g;
  if (prop == Propagation::kUnscented && propagate_unscented(K, robot, mount, X, C, *p, &g)) {
    return g;
  }
  return propagate(*p, J, robot, mount, C);
}

}  // namespace

Result<PixelGaussian> back_project(const CameraIntrinsics& K, const PoseWithCovariance& robot,
                                   const CameraMount& mount, const Eigen::Vector3d& point,
                                   const Eigen::Matrix3d& point_cov, Propagation prop) {
  MCDT_RETURN_IF_ERROR(check_inputs(K, robot, mount, point, point_cov).with_context("back_project"));
  auto g = project_one(K, robot, mount, point, point_cov, prop);
  if (!g) return g.status().with_context("back_project");
  return g;
}

PersonPoints person_points(const Eigen::Vector3d& c, const Eigen::Matrix3d& cov,
                           const PersonHeightPrior& height) {
  PersonPoints pts;
  const Eigen::Vector3d half(0, 0, 0.5 * height.mean);
  pts.center = c;
  pts.head = c + half;
  pts.feet = c - half;
  pts.center_cov = cov;
  pts.head_cov = cov;
  pts.feet_cov = cov;
  const double vz = 0.25 * height.stddev * height.stddev;
  pts.head_cov(2, 2) += vz;
  pts.feet_cov(2, 2) += vz;
  return pts;
}

Result<PersonImage> back_project_person(const CameraIntrinsics& K, const PoseWithCovariance& robot,
                                        const CameraMount& mount, const Eigen::Vector3d& c,
                                        const Eigen::Matrix3d& cov,
                                        const PersonHeightPrior& height, Propagation prop) {
  MCDT_RETURN_IF_ERROR(check_inputs(K, robot, mount, c, cov).with_context("back_project_person"));
  if (!std::isfinite(height.mean) || !(height.mean > 0) || !std::isfinite(height.stddev) ||
      height.stddev < 0) {
    return InvalidArgument("back_project_person: height prior needs mean > 0, stddev >= 0 (m)");
  }
  const PersonPoints pts = person_points(c, cov, height);
  PersonImage img;
  const Eigen::Vector3d* X[3] = {&pts.head, &pts.center, &pts.feet};
  const Eigen::Matrix3d* C[3] = {&pts.head_cov, &pts.center_cov, &pts.feet_cov};
  PixelGaussian* out[3] = {&img.head, &img.center, &img.feet};
  for (int i = 0; i < 3; ++i) {
    auto g = project_one(K, robot, mount, *X[i], *C[i], prop);
    if (!g) return g.status().with_context("back_project_person");
    *out[i] = *g;
  }
  return img;
}

}  // namespace mcdt::geometry
