#pragma once
/// \file
/// Person box -> 3D world measurement with covariance (METHOD.md Step 1b).
///
/// Model. The person is an upright vertical segment of height H ~ N(mu_H, sigma_H^2)
/// with centroid P (world). Its head P + (H/2) e_z projects to the box top edge, its feet
/// P - (H/2) e_z to the bottom edge, and P itself to the box centre column:
///
///     v(P + H/2 e_z) = top,   v(P - H/2 e_z) = bottom,   u(P) = (left + right) / 2
///
/// three equations in the three unknowns of P, solved by Newton iteration started from
/// the least-squares meeting point of the head ray and the feet ray (no angles, so no
/// asin/atan trouble anywhere up to the image corners). A solution must lie in front of
/// the camera with the head above the feet in the image.
///
/// Uncertainty. The inputs are the four edges (independent, variances in px^2), H, the
/// robot's 6D pose (6x6) and optionally the camera mount (6x6). By default they are
/// pushed through the solve by an unscented transform with sigma points at +-sqrt(3)
/// standard deviations along each whitened input axis (kappa = 3 - n, exact for
/// Gaussian fourth moments per axis), the covariance accumulated axis by axis so it is
/// always positive semi-definite. Over 1000 random geometries (person filling >= half the
/// ROI) it matches a 20000-sample Monte-Carlo to 6 % (sd) and 3.3 % of the sd (mean),
/// where first order misses the mean by up to 17 % of the sd: depth goes as
/// 1/(bottom - top) and the box noise is a sizeable fraction of the box (docs/math.md). First order is available (Propagation::kFirstOrder) and is the
/// fallback when a sigma point leaves the valid domain (e.g. a truncated top edge whose
/// variance is (ROI side)^2 / 4).
///
/// \code
///   using namespace mcdt::geometry;
///   BoundingBox box{400, 640, 980, 1060};
///   auto var = edge_variances(box, roi, EdgeNoiseModel{});
///   auto m = box_to_world(box, var, CameraIntrinsics::reference_simulated(),
///                         CameraMount::reference(), robot_pose, PersonHeightPrior{});
///   if (!m) return m.status();
///   use(m->z, m->Q);
/// \endcode

#include <Eigen/Core>

#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/geometry/frames.hpp"
#include "mcdt/geometry/image_types.hpp"
#include "mcdt/status.hpp"

namespace mcdt::geometry {

/// The person's height prior. mu_H = 1.69 m as in the reference launch file; sigma_H is
/// a parameter (0.1 m: adult height spread; raise it for non-upright poses).
struct PersonHeightPrior {
  double mean = 1.69;    ///< m
  double stddev = 0.10;  ///< m
};

/// Box-edge noise relative to the ROI the detector saw (paper Table I): an edge's pixel
/// variance is rel_var * (ROI side)^2, the side being the ROI height for top/bottom and
/// the ROI width for left/right. Detectors whose error scales with the person instead
/// (hog_people, measured: docs/results-vision.md) add box_rel_var * (box side)^2, the box's
/// own height for top/bottom and width for left/right (0 by default: the paper's model).
/// An edge within `truncation_tolerance_px` of the ROI border is truncated (the person
/// continues beyond it) and gets (ROI side)^2 / 4.
struct EdgeNoiseModel {
  double rel_var_top = 0.0014;
  double rel_var_bottom = 0.0045;
  double rel_var_left = 0.0039;
  double rel_var_right = 0.0035;
  double truncation_tolerance_px = 1.0;
  double box_rel_var_top = 0, box_rel_var_bottom = 0, box_rel_var_left = 0, box_rel_var_right = 0;
};

/// Per-edge pixel variances, px^2, and which edges were truncated.
struct EdgeVariances {
  double top = 0, bottom = 0, left = 0, right = 0;
  bool top_truncated = false, bottom_truncated = false;
  bool left_truncated = false, right_truncated = false;
};

/// Edge variances of `box` detected in `roi` (both full-image pixels).
EdgeVariances edge_variances(const BoundingBox& box, const ImageRect& roi,
                             const EdgeNoiseModel& model = {});

enum class Propagation {
  kUnscented,   ///< default; falls back to first order if a sigma point is invalid
  kFirstOrder,  ///< Jacobians by the implicit function theorem, analytic
};

/// Which mean to report as z.
enum class MeasurementMean {
  /// E[P] over the input distribution (the unscented mean; with kFirstOrder, the point
  /// solution). This is what a Monte-Carlo of the inputs reproduces. Default.
  kPropagated,
  /// The point solution P(box, mu_H, pose): the solve at the nominal inputs.
  kPoint,
  /// 2 * point - propagated: removes the second-order bias of 1/(bottom - top), the
  /// better estimate of the true position when the box itself is the noisy quantity
  /// (docs/math.md, "Which mean").
  kDebiased,
};

struct BoxToWorldOptions {
  Propagation propagation = Propagation::kUnscented;
  MeasurementMean mean = MeasurementMean::kPropagated;
  /// With kUnscented: when a sigma point has no solution (a truncated edge, a view close
  /// to the nadir vanishing point), use first order and say so in propagation_used
  /// (true), or fail with InvalidArgument (false) for callers that want only
  /// measurements whose Gaussian is trustworthy.
  bool allow_first_order_fallback = true;
};

/// A world measurement of the person's centroid.
struct WorldMeasurement {
  Eigen::Vector3d z = Eigen::Vector3d::Zero();  ///< world, m
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();  ///< world, m^2
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< the point solution
  double depth = 0;                 ///< depth of P along the optical axis, m
  Propagation propagation_used = Propagation::kUnscented;
};

/// The deterministic solve: the centroid P for given edges, height and (possibly
/// perturbed) pose and mount. Fails (InvalidArgument) when no solution lies in front of
/// the camera with the head above the feet, or the geometry is degenerate.
Result<Eigen::Vector3d> solve_person_centroid(const BoundingBox& box, double height,
                                              const CameraIntrinsics& K, const Pose& pose,
                                              const CameraMount& mount);

/// Box -> (z, Q). Validates everything first: finite values, PSD covariances, a box
/// inside the image with positive size, positive variances, valid intrinsics and mount,
/// mu_H > 0, sigma_H >= 0. Each failure is an InvalidArgument naming the input.
Result<WorldMeasurement> box_to_world(const BoundingBox& box, const EdgeVariances& edge_var,
                                      const CameraIntrinsics& K, const CameraMount& mount,
                                      const PoseWithCovariance& robot,
                                      const PersonHeightPrior& height = {},
                                      const BoxToWorldOptions& options = {});

}  // namespace mcdt::geometry
