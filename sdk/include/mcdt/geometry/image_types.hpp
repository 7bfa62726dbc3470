#pragma once
/// \file
/// Boxes and rectangles in full-image pixel coordinates (u right, v down; see
/// camera_intrinsics.hpp for the pixel convention).

#include "mcdt/status.hpp"

namespace mcdt::geometry {

/// A detection box by its four edges, full-image pixels. top < bottom, left < right.
struct BoundingBox {
  double top = 0, bottom = 0, left = 0, right = 0;

  double height() const { return bottom - top; }
  double width() const { return right - left; }
  double center_u() const { return 0.5 * (left + right); }
};

/// An axis-aligned rectangle: top-left corner and size, full-image pixels.
struct ImageRect {
  double x = 0, y = 0, width = 0, height = 0;

  double left() const { return x; }
  double right() const { return x + width; }
  double top() const { return y; }
  double bottom() const { return y + height; }
  /// True when `box` lies inside this rectangle (edges may touch).
  bool contains(const BoundingBox& box) const {
    return box.left >= x && box.right <= x + width && box.top >= y && box.bottom <= y + height;
  }
  /// The whole image [0, w] x [0, h].
  static ImageRect whole_image(int w, int h) { return {0, 0, double(w), double(h)}; }
};

/// Finite edges, positive height and width, inside [-1, width] x [-1, height]
/// (half a pixel of slack beyond the image's [-0.5, size - 0.5] extent).
Status validate_box(const BoundingBox& box, int image_width, int image_height);

}  // namespace mcdt::geometry
