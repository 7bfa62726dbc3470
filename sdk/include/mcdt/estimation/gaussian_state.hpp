#pragma once
/// \file
/// A Gaussian belief over a state vector at a time.
///
/// Fixed-size (e.g. GaussianState<6>, the person's [p, v] in world ENU) for speed, or
/// GaussianState<Eigen::Dynamic> when the size is known only at run time.

#include <Eigen/Core>

namespace mcdt::estimation {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

template <int N>
struct GaussianState {
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;

  Vector mean;
  Matrix covariance;
  double time = 0;  ///< seconds, the clock of the measurements

  int size() const { return int(mean.size()); }
};

/// The person tracker's state: [x, y, z, vx, vy, vz] in world ENU (m, m/s).
using PersonState = GaussianState<6>;
using GaussianStateX = GaussianState<Eigen::Dynamic>;

}  // namespace mcdt::estimation
