#pragma once
/// \file
/// Frames, robot poses and the camera mount: the conventions every other geometry
/// function relies on.
///
/// World frame W: local ENU, right-handed. x east, y north, z up, metres. The SDK never
/// uses NED; convert at the boundary if a source delivers NED.
///
/// Body frame B: FLU (x forward, y left, z up), origin at the robot's reference point.
///
/// Orientation: roll, pitch, yaw as Z-Y-X intrinsic Euler angles (yaw about z, then
/// pitch about the new y, then roll about the newest x), i.e.
///
///     R_WB = Rz(yaw) * Ry(pitch) * Rx(roll),   x_W = R_WB * x_B + p_W.
///
/// With FLU a positive pitch turns the nose DOWN (Ry rotates +x towards -z), yaw 0
/// faces east and yaw +pi/2 faces north. Angles in radians.
///
/// Pose covariance: 6x6 over [x, y, z, roll, pitch, yaw] (m^2, rad^2), the
/// perturbation being additive on the position and on the three Euler angles.
///
/// Camera optical frame C: x right, y down, z forward along the optical axis (OpenCV).
/// The mount gives R_BC (columns: the optical axes expressed in the body) and the
/// optical centre's offset t_BC in the body:
///
///     x_B = R_BC * x_C + t_BC,   so   x_W = R_WB * (R_BC * x_C + t_BC) + p_W.
///
/// An uncertain mount has a 6x6 covariance over [dt (body, m), dtheta (body, rad)]:
/// the true mount is t_BC + dt and Exp(dtheta) * R_BC (rotation vector, left-multiplied
/// in the body frame).
///
/// \code
///   auto mount = mcdt::geometry::CameraMount::pitched_down(M_PI / 4, {0.18, 0, -0.07});
///   mcdt::geometry::Pose pose{{0, 0, 8}, {0, 0, M_PI / 2}};   // 8 m up, facing north
///   mcdt::geometry::RigidTransform T_WC = camera_in_world(pose, mount);
/// \endcode

#include <optional>

#include <Eigen/Core>

#include "mcdt/status.hpp"

namespace mcdt::geometry {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// R = Rz(yaw) * Ry(pitch) * Rx(roll) for rpy = (roll, pitch, yaw).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy);

/// Inverse of rotation_from_rpy, pitch in [-pi/2, pi/2] (uses atan2 throughout).
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

/// Rotation vector -> rotation matrix (Rodrigues; exact series near zero).
Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& theta);

/// [a]x, the matrix with skew(a) * b = a x b.
Eigen::Matrix3d skew(const Eigen::Vector3d& a);

/// A robot's 6D pose in the world: position p_W and Z-Y-X Euler angles (roll, pitch, yaw).
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  ///< (roll, pitch, yaw), rad

  Eigen::Matrix3d rotation() const { return rotation_from_rpy(rpy); }  ///< R_WB
};

/// A pose and its 6x6 covariance over [x, y, z, roll, pitch, yaw]. Zero = exactly known.
struct PoseWithCovariance {
  Pose pose;
  Matrix6d covariance = Matrix6d::Zero();
};

/// x_to = R * x_from + t.
struct RigidTransform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return R * x + t; }
  RigidTransform inverse() const { return {R.transpose(), -R.transpose() * t}; }
};

/// The camera's rigid mount on the body.
struct CameraMount {
  Eigen::Matrix3d R_BC = Eigen::Matrix3d::Identity();  ///< optical axes in the body
  Eigen::Vector3d t_BC = Eigen::Vector3d::Zero();      ///< optical centre in the body, m
  /// Optional 6x6 covariance over [dt (m), dtheta (rad)], both in the body frame.
  std::optional<Matrix6d> covariance;

  /// Camera looking forward along body +x, then pitched down by `pitch_down` rad
  /// (0 = horizon, pi/2 = straight down), optical centre at `offset` in the body.
  static CameraMount pitched_down(double pitch_down, const Eigen::Vector3d& offset);

  /// The reference mount: 45 deg down, offset [0.18, 0, -0.07] m.
  static CameraMount reference();

  /// Finite, R_BC orthonormal with det +1, covariance (if any) symmetric PSD.
  Status validate() const;
};

/// T_WB for a pose.
RigidTransform body_in_world(const Pose& pose);

/// T_WC = T_WB * T_BC: camera optical frame -> world.
RigidTransform camera_in_world(const Pose& pose, const CameraMount& mount);

/// Finite position and angles.
Status validate_pose(const PoseWithCovariance& pose);

}  // namespace mcdt::geometry
