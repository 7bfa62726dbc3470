#include "mcdt/estimation/ellipse.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "mcdt/estimation/covariance.hpp"

namespace mcdt::estimation {

Result<Ellipse2> covariance_ellipse(const Eigen::Vector2d& center, const Eigen::Matrix2d& covariance, double k) {
  if (!(k > 0) || !std::isfinite(k)) return InvalidArgument("ellipse: k must be a positive number");
  MCDT_RETURN_IF_ERROR(check_finite(center, "ellipse centre"));
  MCDT_RETURN_IF_ERROR(check_covariance(covariance, "ellipse covariance"));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(covariance);
  // Ascending eigenvalues; a PSD matrix may still give -1e-17: clamp to zero.
  const Eigen::Vector2d lambda = eig.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  Ellipse2 e;
  e.center = center;
  e.semi_major = k * std::sqrt(lambda(1));
  e.semi_minor = k * std::sqrt(lambda(0));
  e.angle_rad = std::atan2(major.y(), major.x());
  if (e.angle_rad <= -M_PI / 2) e.angle_rad += M_PI;
  if (e.angle_rad > M_PI / 2) e.angle_rad -= M_PI;
  return e;
}

}  // namespace mcdt::estimation
