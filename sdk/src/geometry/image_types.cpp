#include "mcdt/geometry/image_types.hpp"

#include <cmath>
#include <string>

namespace mcdt::geometry {

Status validate_box(const BoundingBox& b, int w, int h) {
  if (!std::isfinite(b.top) || !std::isfinite(b.bottom) || !std::isfinite(b.left) ||
      !std::isfinite(b.right)) {
    return InvalidArgument("box has a NaN/inf edge");
  }
  if (!(b.bottom > b.top) || !(b.right > b.left)) {
    return InvalidArgument("box has zero or negative size (top " + std::to_string(b.top) +
                           ", bottom " + std::to_string(b.bottom) + ", left " +
                           std::to_string(b.left) + ", right " + std::to_string(b.right) +
                           "); expected top < bottom and left < right in pixels, v downward");
  }
  if (b.left < -1.0 || b.top < -1.0 || b.right > w || b.bottom > h) {
    return InvalidArgument("box (top " + std::to_string(b.top) + ", bottom " +
                           std::to_string(b.bottom) + ", left " + std::to_string(b.left) +
                           ", right " + std::to_string(b.right) + ") lies outside the " +
                           std::to_string(w) + "x" + std::to_string(h) +
                           " image; boxes must be in full-image pixels (map ROI boxes back first)");
  }
  return OkStatus();
}

}  // namespace mcdt::geometry
