#pragma once
/// \file
/// World point with covariance -> pixel with covariance (METHOD.md Step 9). By default
/// first order:
///
///     mean = pi(X), Sigma_uv = J_X Sigma_X J_X^T + J_pose Sigma_pose J_pose^T
///                              + J_mount Sigma_mount J_mount^T
///
/// with the analytic Jacobians of project_world_point() (distortion included); the
/// point, the pose and the mount are independent inputs. Propagation::kUnscented uses
/// the same per-axis sigma-point rule as box_to_world (+-sqrt(3) sd along each whitened
/// input axis) and also captures the second-order shift of the mean that perspective
/// causes (1/Z) and rotation: first order is within 10 % (sd) / 5 % (mean, of the
/// largest sd) of a Monte-Carlo while the point's sd stays below ~2.5 % of its distance
/// and the pose's below 1 % / 1 deg; the unscented version also with 6 % and 0.3 m / 2 deg
/// (tests/geometry/back_projection_test.cpp).
///
/// \code
///   auto px = back_project(K, robot, mount, person_mean, person_cov);
///   if (px) draw(px->mean, px->covariance);
/// \endcode

#include <Eigen/Core>

#include "mcdt/geometry/box_measurement.hpp"
#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/geometry/frames.hpp"
#include "mcdt/status.hpp"

namespace mcdt::geometry {

/// A pixel and its 2x2 covariance (px, px^2).
struct PixelGaussian {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double depth = 0;  ///< depth of the point along the optical axis, m
  /// kUnscented was asked for but a sigma point was behind the camera: first order used.
  Propagation propagation_used = Propagation::kFirstOrder;

  double sigma_u() const;
  double sigma_v() const;
};

/// Back-projects X_W ~ N(point, point_cov). The robot pose covariance (robot.covariance)
/// and the mount covariance (if any) are included. Fails with InvalidArgument on
/// non-finite or non-PSD input, OutOfRange when the point is not in front of the camera.
Result<PixelGaussian> back_project(const CameraIntrinsics& K, const PoseWithCovariance& robot,
                                   const CameraMount& mount, const Eigen::Vector3d& point,
                                   const Eigen::Matrix3d& point_cov,
                                   Propagation propagation = Propagation::kFirstOrder);

/// The three points of an upright person with centroid P: head = P + (mu_H/2) e_z,
/// centre = P, feet = P - (mu_H/2) e_z, each with the position covariance plus, for head
/// and feet, sigma_H^2 / 4 on z (the ends move with the height).
struct PersonPoints {
  Eigen::Vector3d head, center, feet;
  Eigen::Matrix3d head_cov, center_cov, feet_cov;
};
PersonPoints person_points(const Eigen::Vector3d& centroid, const Eigen::Matrix3d& centroid_cov,
                           const PersonHeightPrior& height = {});

/// Head, centre and feet back-projected.
struct PersonImage {
  PixelGaussian head, center, feet;
};
Result<PersonImage> back_project_person(const CameraIntrinsics& K,
                                        const PoseWithCovariance& robot,
                                        const CameraMount& mount,
                                        const Eigen::Vector3d& centroid,
                                        const Eigen::Matrix3d& centroid_cov,
                                        const PersonHeightPrior& height = {},
                                        Propagation propagation = Propagation::kFirstOrder);

}  // namespace mcdt::geometry
