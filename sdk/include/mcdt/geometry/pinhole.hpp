#pragma once
/// \file
/// Projection and un-projection with the camera model of camera_intrinsics.hpp, with
/// analytic Jacobians for covariance propagation.
///
/// Un-projection inverts the distortion by damped Newton iteration to 1e-15 in
/// normalised coordinates (cv::undistortPoints' default is 5 fixed-point steps, which
/// is not exact; ours agrees with it run to convergence, see tests/geometry).

#include <optional>

#include <Eigen/Core>

#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/geometry/frames.hpp"

namespace mcdt::geometry {

/// Normalised undistorted (x, y) -> normalised distorted (x_d, y_d); optional 2x2
/// Jacobian d(x_d)/d(x).
Eigen::Vector2d distort_normalized(const CameraIntrinsics& K, const Eigen::Vector2d& x,
                                   Eigen::Matrix2d* jacobian = nullptr);

/// Inverse of distort_normalized; std::nullopt if Newton does not converge.
std::optional<Eigen::Vector2d> undistort_normalized(const CameraIntrinsics& K,
                                                    const Eigen::Vector2d& x_d);

/// Camera-frame point -> pixel. Requires X_C.z() > 0 (not checked here; see
/// project_world_point). Optional 2x3 Jacobian d(u, v)/d(X_C).
Eigen::Vector2d project_camera_point(const CameraIntrinsics& K, const Eigen::Vector3d& X_C,
                                     Eigen::Matrix<double, 2, 3>* jacobian = nullptr);

/// Pixel -> ray direction in the camera frame, scaled so that z = 1 (so any point on it
/// is X_C = s * ray, s > 0 its depth). std::nullopt if the distortion cannot be inverted.
std::optional<Eigen::Vector3d> pixel_to_camera_ray(const CameraIntrinsics& K,
                                                   const Eigen::Vector2d& uv);

/// Pixel -> unit ray direction in the world, from the camera centre camera_in_world().t.
std::optional<Eigen::Vector3d> pixel_to_world_ray(const CameraIntrinsics& K, const Pose& pose,
                                                  const CameraMount& mount,
                                                  const Eigen::Vector2d& uv);

/// Jacobians of one world point's pixel, all evaluated at the nominal pose and mount.
struct ProjectionJacobians {
  Eigen::Matrix<double, 2, 3> d_point;  ///< d(u,v)/d(X_W)
  Eigen::Matrix<double, 2, 6> d_pose;   ///< d(u,v)/d[x, y, z, roll, pitch, yaw]
  Eigen::Matrix<double, 2, 6> d_mount;  ///< d(u,v)/d[dt, dtheta] of the mount
};

/// A world point seen by the camera.
struct WorldProjection {
  Eigen::Vector2d pixel;
  Eigen::Vector3d point_camera;  ///< X_C; depth = point_camera.z()
};

/// World point -> pixel. Fails with OutOfRange when the point is not in front of the
/// camera (depth <= 1e-6 m). Fills `jacobians` when given.
Result<WorldProjection> project_world_point(const CameraIntrinsics& K, const Pose& pose,
                                            const CameraMount& mount,
                                            const Eigen::Vector3d& X_W,
                                            ProjectionJacobians* jacobians = nullptr);

}  // namespace mcdt::geometry
