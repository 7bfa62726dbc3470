#pragma once
/// \file
/// The next detection ROI from the predicted person (paper Eqs. 1-2, METHOD.md Steps 8-9).
///
/// Given the person's predicted centroid N(p, Sigma_p) at the next detection time, the
/// head, centre and feet are back-projected with their covariances (back_projection.hpp)
/// and, with image v growing downward,
///
///     top    = v_head - k sigma_v(head)
///     bottom = v_feet + k sigma_v(feet)
///     height = max(bottom - top, min_height_px),   width = aspect * height
///     centre column = u_centre
///
/// (the paper writes "+3 sigma" for the top and "-3 sigma" for the bottom in its own
/// image convention; the intent, a margin outward, is what is implemented). The ROI is
/// then moved, not shrunk, to lie inside the image; only when it is larger than the
/// image in a direction is it cut to the image there (aspect ratio lost, status kClipped).
///
/// When the prediction is behind the camera, or the ROI does not overlap the image, the
/// status says so and `rect` is the whole image: callers then search everything (the
/// reference code's centred 4:3 crop never searched the image sides).
///
/// \code
///   auto roi = compute_active_roi(K, robot, mount, p_pred, P_pred);
///   if (!roi) return roi.status();           // NaN / non-PSD input
///   if (roi->use_whole_image()) ...          // lost track: search all of it
///   detector.run(image, roi->rect);
/// \endcode

#include <Eigen/Core>

#include "mcdt/geometry/back_projection.hpp"
#include "mcdt/geometry/image_types.hpp"

namespace mcdt::geometry {

struct ActiveRoiOptions {
  double k_sigma = 3.0;         ///< paper: 3 (the reference launch effectively used 1)
  double aspect = 4.0 / 3.0;    ///< width : height (majority of the training images)
  double min_height_px = 30.0;  ///< 10 % of the 300 px detector input
  /// Upper bound on the ROI height as a multiple of the predicted person height in the
  /// image (0: none, the paper's Eqs. 1-2 as written). The paper notes that the
  /// detection chance falls below 30 % relative height, "thus forming an upper boundary
  /// for desired ROI size": 1 / 0.3 = 3.33 keeps a correctly predicted person detectable
  /// when the track is uncertain, at the cost of the k-sigma coverage. A capped ROI is
  /// centred on the predicted person.
  double max_height_factor = 0.0;
  PersonHeightPrior height;
  /// How head/centre/feet are back-projected (first order as in the paper).
  Propagation propagation = Propagation::kFirstOrder;
};

enum class RoiStatus {
  kInside,        ///< ROI as computed, fully inside the image (possibly moved)
  kClipped,       ///< larger than the image in a direction: cut to the image there
  kBehindCamera,  ///< head, centre or feet not in front of the camera: whole image
  kOffImage,      ///< the ROI would not overlap the image: whole image
};

const char* to_string(RoiStatus s);

struct ActiveRoi {
  ImageRect rect;                  ///< full-image pixels, inside [0, w] x [0, h]
  RoiStatus status = RoiStatus::kInside;
  PersonImage person;              ///< the back-projected points (valid when not behind)

  bool use_whole_image() const {
    return status == RoiStatus::kBehindCamera || status == RoiStatus::kOffImage;
  }
};

/// Fails only on bad input (InvalidArgument: NaN/inf, non-PSD covariance, invalid
/// intrinsics, options out of range); geometry that cannot give a ROI is a status.
Result<ActiveRoi> compute_active_roi(const CameraIntrinsics& K, const PoseWithCovariance& robot,
                                     const CameraMount& mount,
                                     const Eigen::Vector3d& predicted_position,
                                     const Eigen::Matrix3d& predicted_covariance,
                                     const ActiveRoiOptions& options = {});

}  // namespace mcdt::geometry
