#include "mcdt/estimation/chi_square.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>

namespace mcdt::estimation {

double chi_square_quantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof > 0) || !std::isfinite(dof)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

double chi_square_cdf(double x, double dof) {
  if (!(dof > 0) || std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  if (x <= 0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return boost::math::cdf(boost::math::chi_squared_distribution<double>(dof), x);
}

Result<ChiSquareGate> ChiSquareGate::make(int dof, double probability) {
  if (dof <= 0) return InvalidArgument("chi-square gate: dof must be > 0");
  if (!(probability > 0 && probability < 1)) {
    return InvalidArgument("chi-square gate: probability must be in (0, 1), e.g. 0.99 (got " +
                           std::to_string(probability) + ")");
  }
  ChiSquareGate g;
  g.dof = dof;
  g.probability = probability;
  g.threshold = chi_square_quantile(probability, dof);
  return g;
}

ChiSquareBand average_chi_square_band(int dof, int runs, double confidence) {
  ChiSquareBand b;
  if (dof <= 0 || runs <= 0 || !(confidence > 0 && confidence < 1)) {
    b.lower = b.upper = std::numeric_limits<double>::quiet_NaN();
    return b;
  }
  const double n = double(dof) * runs;
  b.lower = chi_square_quantile(0.5 * (1 - confidence), n) / runs;
  b.upper = chi_square_quantile(0.5 * (1 + confidence), n) / runs;
  return b;
}

}  // namespace mcdt::estimation
