#pragma once
/// \file
/// Chi-square quantiles, the gate built on them, and the two-sided consistency band for
/// averaged NEES/NIS (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to
/// Tracking and Navigation", Sec. 5.4).

#include "mcdt/status.hpp"

namespace mcdt::estimation {

/// The p-quantile of chi-square with `dof` degrees of freedom (boost::math);
/// p in (0, 1), dof > 0. Returns NaN outside that domain.
double chi_square_quantile(double p, double dof);

/// P(X <= x) for X ~ chi-square(dof).
double chi_square_cdf(double x, double dof);

/// Accepts a squared Mahalanobis distance d^2 = y^T S^-1 y when d^2 <= the
/// `probability` quantile of chi-square(dof): a true measurement passes with that
/// probability.
struct ChiSquareGate {
  int dof = 3;
  double probability = 0.99;
  double threshold = 0;  ///< chi-square quantile; d^2 above it is rejected

  static Result<ChiSquareGate> make(int dof, double probability);
  bool accepts(double d2) const { return d2 <= threshold; }
};

/// The interval that the average of `runs` independent chi-square(dof) values (e.g. the
/// NEES of one time step averaged over Monte-Carlo runs) falls in with probability
/// `confidence`:  [q((1-c)/2, runs*dof) / runs, q((1+c)/2, runs*dof) / runs].
struct ChiSquareBand {
  double lower = 0, upper = 0;
  bool contains(double average) const { return average >= lower && average <= upper; }
};
ChiSquareBand average_chi_square_band(int dof, int runs, double confidence = 0.95);

}  // namespace mcdt::estimation
