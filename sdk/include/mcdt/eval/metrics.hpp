#pragma once
/// \file
/// The paper's accuracy measures (Sec. IV) and consistency checks against ground truth.
///
/// The paper had no ground truth, so it measured against a reference fitted to each
/// dataset: for the stationary person, the mean of all estimates; for the moving person,
/// the horizontal, north-aligned square of known side that minimises the mean squared
/// distance of the estimates to its outline. Errors are distances to that reference,
/// in 2D (ground plane) and 3D. With a simulator we also have the truth, so both are given.
///
/// \code
///   std::vector<Eigen::Vector3d> est = ...;
///   auto ref = mcdt::eval::mean_point_errors(est);            // stationary
///   auto sq  = mcdt::eval::fit_square(est, 3.0);              // moving
///   double mse2d = mcdt::eval::mean_square(sq.errors_2d);
/// \endcode

#include <vector>

#include <Eigen/Core>

namespace mcdt::eval {

/// Per-sample errors against a reference, in 2D (x, y) and 3D.
struct ReferenceErrors {
  std::vector<double> errors_2d;
  std::vector<double> errors_3d;
};

double mean(const std::vector<double>& v);
double mean_square(const std::vector<double>& v);

/// The mean of the estimates (zero when there are none).
Eigen::Vector3d mean_point(const std::vector<Eigen::Vector3d>& estimates);

/// Stationary: reference = mean of all estimates.
ReferenceErrors mean_point_errors(const std::vector<Eigen::Vector3d>& estimates);

/// A horizontal, north-aligned square outline: centre (x, y), height z, side length.
struct Square {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double z = 0;
  double side = 3.0;

  /// The closest point of the outline (at height z) to `p`.
  Eigen::Vector3d closest_point(const Eigen::Vector3d& p) const;
};

struct SquareFit {
  Square square;
  ReferenceErrors errors;  ///< distances to the fitted outline
  int iterations = 0;
};

/// Moving: fits the square's centre and height to minimise the mean squared 3D distance
/// of the estimates to its outline (the side is known). Alternates closest-point
/// assignment and the least-squares translation, from several starts; keeps the best.
SquareFit fit_square(const std::vector<Eigen::Vector3d>& estimates, double side);

/// Errors against ground truth sampled at the same instants.
ReferenceErrors truth_errors(const std::vector<Eigen::Vector3d>& estimates,
                             const std::vector<Eigen::Vector3d>& truth);

/// Normalised estimation error squared of position estimates: e^T P^-1 e per sample.
std::vector<double> position_nees(const std::vector<Eigen::Vector3d>& estimates,
                                  const std::vector<Eigen::Matrix3d>& covariances,
                                  const std::vector<Eigen::Vector3d>& truth);

}  // namespace mcdt::eval
