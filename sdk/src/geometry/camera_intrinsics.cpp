#include "mcdt/geometry/camera_intrinsics.hpp"

#include <cmath>
#include <string>

#include "mcdt/geometry/pinhole.hpp"

namespace mcdt::geometry {

Eigen::Matrix3d CameraIntrinsics::camera_matrix() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

CameraIntrinsics CameraIntrinsics::reference_simulated() {
  CameraIntrinsics K;
  K.fx = K.fy = 1470.33;
  K.cx = 1020.5;
  K.cy = 543.5;
  K.width = 2040;
  K.height = 1086;
  return K;
}

Status CameraIntrinsics::validate() const {
  const double v[] = {fx, fy, cx, cy, k1, k2, p1, p2, k3};
  const char* names[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(v[i])) {
      return InvalidArgument(std::string("camera intrinsics: ") + names[i] + " is NaN/inf");
    }
  }
  if (!(fx > 0) || !(fy > 0)) {
    return InvalidArgument("camera intrinsics: fx and fy must be > 0 px (got " +
                           std::to_string(fx) + ", " + std::to_string(fy) + ")");
  }
  if (width <= 0 || height <= 0) {
    return InvalidArgument("camera intrinsics: width and height must be > 0 (got " +
                           std::to_string(width) + "x" + std::to_string(height) + ")");
  }
  if (cx < -0.5 || cx > width - 0.5 || cy < -0.5 || cy > height - 0.5) {
    return InvalidArgument("camera intrinsics: principal point (" + std::to_string(cx) + ", " +
                           std::to_string(cy) + ") is outside the " + std::to_string(width) +
                           "x" + std::to_string(height) + " image");
  }
  if (!has_distortion()) return OkStatus();
  // The undistorted radius that reaches the farthest image corner must lie on the
  // increasing branch of r -> r (1 + k1 r^2 + k2 r^4 + k3 r^6).
  const double corners[4][2] = {{-0.5, -0.5}, {width - 0.5, -0.5}, {-0.5, height - 0.5},
                                {width - 0.5, height - 0.5}};
  double rd_max = 0;
  for (auto& c : corners) {
    rd_max = std::max(rd_max, std::hypot((c[0] - cx) / fx, (c[1] - cy) / fy));
  }
  {
    double r = 0;
    const double dr = rd_max / 2000.0;
    double prev = 0;
    // Walk the radial map until it reaches rd_max (allowing up to 3x r for barrel).
    while (true) {
      r += dr;
      const double r2 = r * r;
      const double val = r * (1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2);
      if (val <= prev) {
        return InvalidArgument(
            "camera intrinsics: the radial distortion (k1, k2, k3) folds over inside the "
            "image (r_d stops increasing before the corners), so pixels near the border "
            "have no unique ray; re-calibrate or crop the image");
      }
      prev = val;
      if (val >= rd_max * 1.05) break;
      if (r > 3.0 * rd_max + 1.0) {
        return InvalidArgument(
            "camera intrinsics: the distortion never reaches the image corners (strong "
            "barrel distortion beyond the model's range)");
      }
    }
  }
  // Newton undistortion must converge at the corners and edge midpoints.
  const double pts[8][2] = {{-0.5, -0.5}, {width - 0.5, -0.5}, {-0.5, height - 0.5},
                            {width - 0.5, height - 0.5}, {width / 2.0, -0.5},
                            {width / 2.0, height - 0.5}, {-0.5, height / 2.0},
                            {width - 0.5, height / 2.0}};
  for (auto& p : pts) {
    const Eigen::Vector2d xd((p[0] - cx) / fx, (p[1] - cy) / fy);
    if (!undistort_normalized(*this, xd)) {
      return InvalidArgument("camera intrinsics: distortion cannot be inverted at pixel (" +
                             std::to_string(p[0]) + ", " + std::to_string(p[1]) + ")");
    }
  }
  return OkStatus();
}

}  // namespace mcdt::geometry
