#include "mcdt/geometry/frames.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "mcdt/estimation/covariance.hpp"

namespace mcdt::geometry {

Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]);
  const double cp = std::cos(rpy[1]), sp = std::sin(rpy[1]);
  const double cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  Eigen::Matrix3d R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
       -sp,     cp * sr,                cp * cr;
  return R;
}

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& theta) {
  const double t2 = theta.squaredNorm();
  const Eigen::Matrix3d S = skew(theta);
  double a, b;  // R = I + a S + b S^2
  if (t2 < 1e-8) {
    a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  return Eigen::Matrix3d::Identity() + a * S + b * S * S;
}

CameraMount CameraMount::pitched_down(double pitch_down, const Eigen::Vector3d& offset) {
  // Optical axes in the body (FLU) for a camera looking along +x:
  // x_C (right) = -y_B, y_C (down) = -z_B, z_C (forward) = +x_B.
  Eigen::Matrix3d R0;
  R0.col(0) = Eigen::Vector3d(0, -1, 0);
  R0.col(1) = Eigen::Vector3d(0, 0, -1);
  R0.col(2) = Eigen::Vector3d(1, 0, 0);
  // Pitch about body +y; positive turns +x towards -z (down).
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(pitch_down, Eigen::Vector3d::UnitY()).toRotationMatrix();
  CameraMount m;
  m.R_BC = Ry * R0;
  m.t_BC = offset;
  return m;
}

CameraMount CameraMount::reference() {
  return pitched_down(M_PI / 4.0, Eigen::Vector3d(0.18, 0.0, -0.07));
}

Status CameraMount::validate() const {
  if (!R_BC.allFinite() || !t_BC.allFinite()) {
    return InvalidArgument("camera mount: R_BC or t_BC has a NaN/inf entry");
  }
  const double orth = (R_BC.transpose() * R_BC - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-6 || R_BC.determinant() < 0) {
    return InvalidArgument(
        "camera mount: R_BC is not a rotation (orthonormal, det +1); build it with "
        "CameraMount::pitched_down() or from a unit quaternion");
  }
  if (covariance) {
    MCDT_RETURN_IF_ERROR(estimation::check_covariance(*covariance, "camera mount covariance"));
  }
  return OkStatus();
}

RigidTransform body_in_world(const Pose& pose) { return {pose.rotation(), pose.position}; }

RigidTransform camera_in_world(const Pose& pose, const CameraMount& mount) {
  const Eigen::Matrix3d R_WB = pose.rotation();
  return {R_WB * mount.R_BC, R_WB * mount.t_BC + pose.position};
}

Status validate_pose(const PoseWithCovariance& p) {
  if (!p.pose.position.allFinite() || !p.pose.rpy.allFinite()) {
    return InvalidArgument("robot pose: position or roll/pitch/yaw has a NaN/inf entry");
  }
  return estimation::check_covariance(p.covariance, "robot pose covariance");
}

}  // namespace mcdt::geometry
