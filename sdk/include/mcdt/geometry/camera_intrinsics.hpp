#pragma once
/// \file
/// Pinhole intrinsics with OpenCV's radial-tangential distortion (k1, k2, p1, p2, k3).
///
/// Pixel coordinates follow OpenCV: u to the right, v downward, the centre of the
/// top-left pixel at (0, 0); the image covers [-0.5, width - 0.5] x [-0.5, height - 0.5].
///
/// A camera-frame point X_C = (X, Y, Z), Z > 0, maps to the pixel
///
///     x = X/Z, y = Y/Z, r^2 = x^2 + y^2, radial = 1 + k1 r^2 + k2 r^4 + k3 r^6
///     x_d = x radial + 2 p1 x y + p2 (r^2 + 2 x^2)
///     y_d = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y
///     u = fx x_d + cx,  v = fy y_d + cy
///
/// which is exactly cv::projectPoints with a 5-coefficient distortion vector (tested).

#include <array>

#include <Eigen/Core>

#include "mcdt/status.hpp"

namespace mcdt::geometry {

struct CameraIntrinsics {
  double fx = 0, fy = 0;  ///< focal lengths, px
  double cx = 0, cy = 0;  ///< principal point, px
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  ///< OpenCV distortion coefficients
  int width = 0, height = 0;                      ///< image size, px

  bool has_distortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }

  /// OpenCV order (k1, k2, p1, p2, k3).
  std::array<double, 5> distortion() const { return {k1, k2, p1, p2, k3}; }

  /// The 3x3 camera matrix K.
  Eigen::Matrix3d camera_matrix() const;

  /// Checks: all finite; fx, fy > 0; width, height > 0; principal point inside the image;
  /// and the distortion invertible over the whole image (radial map r -> r * radial(r)
  /// increasing up to the corners, and Newton undistortion converging at the corners and
  /// edge midpoints). The message names the offending field.
  Status validate() const;

  /// The reference simulated camera: 2040x1086, f = 1470.33 px, c = (1020.5, 543.5),
  /// no distortion.
  static CameraIntrinsics reference_simulated();
};

}  // namespace mcdt::geometry
