#include "mcdt/estimation/covariance.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace mcdt::estimation {

Status check_finite(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& name) {
  if (!m.allFinite()) return InvalidArgument(name + " has a NaN or infinite entry");
  return OkStatus();
}

namespace {

Status check_square_symmetric(const Eigen::Ref<const Eigen::MatrixXd>& c, const std::string& name,
                              double* scale) {
  if (c.rows() != c.cols()) return InvalidArgument(name + " is not square");
  MCDT_RETURN_IF_ERROR(check_finite(c, name));
  *scale = c.cwiseAbs().maxCoeff();
  const double asym = (c - c.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-9 * std::max(*scale, 1e-300)) {
    return InvalidArgument(name + " is not symmetric (max |C - C^T| = " + std::to_string(asym) +
                           "); a covariance must equal its transpose");
  }
  return OkStatus();
}

}  // namespace

Status check_covariance(const Eigen::Ref<const Eigen::MatrixXd>& c, const std::string& name) {
  double scale = 0;
  MCDT_RETURN_IF_ERROR(check_square_symmetric(c, name, &scale));
  if (scale == 0) return OkStatus();
  // Fast path: a Cholesky factorisation with a positive diagonal proves PD.
  Eigen::LLT<Eigen::MatrixXd> llt(c);
  if (llt.info() == Eigen::Success) return OkStatus();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c, Eigen::EigenvaluesOnly);
  const double lmin = es.eigenvalues().minCoeff();
  const double lmax = es.eigenvalues().maxCoeff();
  if (lmin < -1e-12 * std::max(lmax, scale)) {
    return InvalidArgument(name + " is not positive semi-definite (smallest eigenvalue " +
                           std::to_string(lmin) + "); variances must be >= 0 and correlations in [-1, 1]");
  }
  return OkStatus();
}

Status check_positive_definite(const Eigen::Ref<const Eigen::MatrixXd>& c,
                               const std::string& name) {
  double scale = 0;
  MCDT_RETURN_IF_ERROR(check_square_symmetric(c, name, &scale));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c, Eigen::EigenvaluesOnly);
  const double lmin = es.eigenvalues().minCoeff();
  const double lmax = es.eigenvalues().maxCoeff();
  if (!(lmax > 0) || lmin <= 1e-12 * lmax) {
    return InvalidArgument(name + " is not positive definite (smallest eigenvalue " +
                           std::to_string(lmin) + ")");
  }
  return OkStatus();
}

}  // namespace mcdt::estimation
