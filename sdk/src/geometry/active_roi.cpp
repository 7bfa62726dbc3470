#include "mcdt/geometry/active_roi.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/detail/quick_checks.hpp"
#include "mcdt/estimation/covariance.hpp"

namespace mcdt::geometry {

const char* to_string(RoiStatus s) {
  switch (s) {
    case RoiStatus::kInside: return "inside";
    case RoiStatus::kClipped: return "clipped";
    case RoiStatus::kBehindCamera: return "behind_camera";
    case RoiStatus::kOffImage: return "off_image";
  }
  return "unknown";
}

namespace {

/// Places [lo, lo + len) inside [0, size]: moved when it fits, cut when longer.
/// Returns false when the span had to be cut.
bool place(double& lo, double& len, double size) {
  if (len >= size) {
    lo = 0;
    len = size;
    return false;
  }
  lo = std::clamp(lo, 0.0, size - len);
  return true;
}

}  // namespace

Result<ActiveRoi> compute_active_roi(const CameraIntrinsics& K, const PoseWithCovariance& robot,
                                     const CameraMount& mount, const Eigen::Vector3d& p,
                                     const Eigen::Matrix3d& P, const ActiveRoiOptions& o) {
  MCDT_RETURN_IF_ERROR(detail::quick_check_intrinsics(K).with_context("compute_active_roi"));
  if (!std::isfinite(o.k_sigma) || o.k_sigma < 0 || !std::isfinite(o.aspect) ||
      !(o.aspect > 0) || !std::isfinite(o.min_height_px) || o.min_height_px < 0 ||
      !std::isfinite(o.max_height_factor) || o.max_height_factor < 0) {
    return InvalidArgument(
        "compute_active_roi: need k_sigma >= 0, aspect > 0, min_height_px >= 0, max_height_factor >= 0");
  }
  if (!p.allFinite()) {
    return InvalidArgument("compute_active_roi: predicted position has a NaN/inf entry");
  }
  MCDT_RETURN_IF_ERROR(estimation::check_covariance(P, "compute_active_roi: predicted covariance"));

  ActiveRoi roi;
  roi.rect = ImageRect::whole_image(K.width, K.height);
  auto img = back_project_person(K, robot, mount, p, P, o.height, o.propagation);
  if (!img) {
    if (img.status().code() == StatusCode::kOutOfRange) {
      roi.status = RoiStatus::kBehindCamera;
      return roi;
    }
    return img.status().with_context("compute_active_roi");
  }
  roi.person = *img;
  const double top = img->head.mean.y() - o.k_sigma * img->head.sigma_v();
  const double bottom = img->feet.mean.y() + o.k_sigma * img->feet.sigma_v();
  double height = std::max(bottom - top, o.min_height_px);
  double vmid = 0.5 * (top + bottom);
  const double person_px = img->feet.mean.y() - img->head.mean.y();
  if (o.max_height_factor > 0 && person_px > 0 && height > o.max_height_factor * person_px) {
    height = std::max(o.max_height_factor * person_px, o.min_height_px);
    vmid = 0.5 * (img->head.mean.y() + img->feet.mean.y());
  }
  double width = o.aspect * height;
  double x = img->center.mean.x() - 0.5 * width;
  double y = vmid - 0.5 * height;
  const double W = K.width, H = K.height;
  // Off image: the ROI as computed would not overlap the image at all.
  if (x >= W || x + width <= 0 || y >= H || y + height <= 0 || !std::isfinite(x) ||
      !std::isfinite(y)) {
    roi.status = RoiStatus::kOffImage;
    return roi;
  }
  const bool fits_x = place(x, width, W);
  const bool fits_y = place(y, height, H);
  roi.rect = {x, y, width, height};
  roi.status = (fits_x && fits_y) ? RoiStatus::kInside : RoiStatus::kClipped;
  return roi;
}

}  // namespace mcdt::geometry
