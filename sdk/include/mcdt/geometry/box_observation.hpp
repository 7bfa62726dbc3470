#pragma once
/// \file
/// The person box as an image-space measurement: the measurement model of
/// box_measurement.hpp read forwards, from a centroid to the box it predicts.
///
/// box_to_world() turns a box into a 3D point whose depth goes as 1/(bottom - top); with
/// the paper's edge noise (a box-height sd of ~20 % of the box at the ROI sizes the active
/// ROI picks) that point is heavy-tailed and its covariance depends on its own error, so a
/// Kalman filter fed with it is biased along the line of sight (docs/math.md, "Image-space
/// updates"). Here the box itself is the measurement, where the detector's noise really is
/// Gaussian and independent per edge (Table I):
///
///     y = [v_top, v_bottom, u_centre] = h(P) + e,
///     h(P) = [ v(P + H/2 e_z), v(P - H/2 e_z), u(P) ],   H = mu_H,
///     R = diag(var_top, var_bottom, (var_left + var_right) / 4)
///         + J_pose Sigma_pose J_pose^T + J_mount Sigma_mount J_mount^T + j_H sigma_H^2 j_H^T
///         (+ J_P Sigma_P J_P^T when the centroid itself is uncertain nuisance),
///
/// with the Jacobians of the three projections at P and the nominal pose (first order in
/// the pose, mount and height). A truncated edge keeps the (ROI side)^2 / 4 variance of
/// edge_variances(), so it hardly constrains anything.
///
/// Where to linearise (measured, docs/math.md): Jacobians taken at the REPORTED pose
/// correlate with its white noise (0.25 m per axis per frame in the reference), and at the
/// reference's 45 deg view, where the box height changes by only ~1 px per metre of
/// horizontal range, that correlation leaks the well-observed directions' noise into the
/// range: a static 2 m offset estimated from 5000 boxes comes out 1.0 m short (a batch
/// Gauss-Newton gives the same: errors in variables, not a filter defect). Linearised at a
/// pose independent of this frame's noise (`linearization_pose`) it is 0.02 m off.
///
/// \code
///   geometry::BoxObservation obs{box, edge_variances(box, roi), K, mount, pose, {}};
///   auto pred = geometry::predict_box(obs, track_position);
///   if (pred) ekf_update(state, pred->innovation(), pred->noise, H_from(pred->d_centroid));
/// \endcode

#include <optional>

#include <Eigen/Core>

#include "mcdt/geometry/box_measurement.hpp"
#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/geometry/frames.hpp"
#include "mcdt/geometry/image_types.hpp"
#include "mcdt/status.hpp"

namespace mcdt::geometry {

/// A detected person box with everything needed to predict it from a centroid.
struct BoxObservation {
  BoundingBox box;               ///< full-image pixels
  EdgeVariances edge_variances;  ///< px^2 (edge_variances() of the box in its ROI)
  CameraIntrinsics intrinsics;
  CameraMount mount;
  /// The self-pose the box is interpreted from (box_to_world's: bias-corrected, its
  /// covariance including the applied offset's).
  PoseWithCovariance pose;
  PersonHeightPrior height;
  /// Where the Jacobians and R are evaluated, when set (h itself always uses `pose`): a
  /// pose whose error is independent of this frame's, e.g. the same robot's previous
  /// pose. Jacobians at the reported pose correlate with its white noise, which biases the
  /// weakly observed range (see the file comment); unset: `pose`.
  std::optional<Pose> linearization_pose;
  /// The part of pose.covariance's position block that is the applied offset estimate's
  /// covariance: a bias estimator whose state that offset is must not count it twice.
  Eigen::Matrix3d applied_offset_covariance = Eigen::Matrix3d::Zero();

  /// The measured [v_top, v_bottom, u_centre], px.
  Eigen::Vector3d measured() const;
};

/// The box a centroid predicts, its Jacobian and the measurement noise there.
struct BoxPrediction {
  Eigen::Vector3d measured = Eigen::Vector3d::Zero();   ///< [v_top, v_bottom, u_centre], px
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();  ///< h(P), px
  Eigen::Matrix3d d_centroid = Eigen::Matrix3d::Zero();  ///< dh/dP, px/m
  Eigen::Matrix3d noise = Eigen::Matrix3d::Zero();       ///< R, px^2 (symmetric PD)
  double depth = 0;  ///< depth of P along the optical axis, m

  Eigen::Vector3d innovation() const { return measured - predicted; }
};

/// Which of the pose's covariance enters `noise`.
enum class PoseNoise {
  kFull,                 ///< all of obs.pose.covariance (a tracker's update)
  kWithoutAppliedOffset  ///< minus applied_offset_covariance (the offset estimator's own update)
};

struct BoxPredictionOptions {
  PoseNoise pose_noise = PoseNoise::kFull;
  /// The centroid's covariance, to be treated as nuisance too (nullptr: the centroid is
  /// the state being estimated and exact here).
  const Eigen::Matrix3d* centroid_covariance = nullptr;
};

/// h, dh/dP and R at `centroid`. OutOfRange when the
/// head, centre or feet is not in front of the camera; InvalidArgument on NaN/inf or a
/// negative variance.
Result<BoxPrediction> predict_box(const BoxObservation& obs, const Eigen::Vector3d& centroid,
                                  const BoxPredictionOptions& options = {});

}  // namespace mcdt::geometry
