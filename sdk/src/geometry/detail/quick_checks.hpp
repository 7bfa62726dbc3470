#pragma once
// Cheap per-call input checks (the full CameraIntrinsics::validate() is for configuration
// time: it walks the distortion over the image).

#include <cmath>
#include <string>

#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/status.hpp"

namespace mcdt::geometry::detail {

inline Status quick_check_intrinsics(const CameraIntrinsics& K) {
  const double v[] = {K.fx, K.fy, K.cx, K.cy, K.k1, K.k2, K.p1, K.p2, K.k3};
  for (double x : v) {
    if (!std::isfinite(x)) return InvalidArgument("camera intrinsics have a NaN/inf entry");
  }
  if (!(K.fx > 0) || !(K.fy > 0) || K.width <= 0 || K.height <= 0) {
    return InvalidArgument("camera intrinsics: need fx, fy > 0 and a positive image size "
                           "(call CameraIntrinsics::validate() when loading the calibration)");
  }
  return OkStatus();
}

}  // namespace mcdt::geometry::detail
