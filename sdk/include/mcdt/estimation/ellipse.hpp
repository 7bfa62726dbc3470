#pragma once
/// \file
/// The k-sigma ellipse of a 2D Gaussian: the contour (x - m)^T C^-1 (x - m) = k^2, drawn
/// by the video_writer sink (a track's pixel covariance) and the top-down maps (a track's
/// ground-plane covariance). Semi-axes are k sqrt(lambda) of C's eigenvalues; the angle is
/// the major axis' direction from +x towards +y (in whatever frame C is given: image
/// rows grow downward, the ground's y points north).
///
/// \code
///   auto e = mcdt::estimation::covariance_ellipse(px.mean, px.covariance, 3.0);
///   if (e) cv::ellipse(img, {e->center.x(), e->center.y()}, {e->semi_major, e->semi_minor},
///                      e->angle_rad * 180 / M_PI, 0, 360, colour);
/// \endcode

#include <Eigen/Core>

#include "mcdt/status.hpp"

namespace mcdt::estimation {

struct Ellipse2 {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double semi_major = 0, semi_minor = 0;  ///< k sqrt(largest / smallest eigenvalue)
  double angle_rad = 0;                   ///< major axis from +x towards +y, in (-pi/2, pi/2]
};

/// InvalidArgument when the centre or covariance is not finite, the covariance is not
/// symmetric PSD (check_covariance) or k is not positive.
Result<Ellipse2> covariance_ellipse(const Eigen::Vector2d& center, const Eigen::Matrix2d& covariance, double k);

}  // namespace mcdt::estimation
