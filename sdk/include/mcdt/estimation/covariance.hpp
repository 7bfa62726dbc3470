#pragma once
/// \file
/// Input checks for covariance matrices and vectors, shared by geometry and estimation.

#include <string>

#include <Eigen/Core>

#include "mcdt/status.hpp"

namespace mcdt::estimation {

/// OK when every entry is finite.
Status check_finite(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& name);

/// OK when `c` is square, finite, symmetric (to 1e-9 relative to its largest entry) and
/// positive semi-definite (smallest eigenvalue >= -1e-12 * largest). Zero is allowed:
/// an exactly known quantity. The message names `name` and the failing property.
Status check_covariance(const Eigen::Ref<const Eigen::MatrixXd>& c, const std::string& name);

/// As check_covariance, but requires strictly positive definite (Cholesky succeeds and
/// the smallest eigenvalue > 1e-12 * largest).
Status check_positive_definite(const Eigen::Ref<const Eigen::MatrixXd>& c,
                               const std::string& name);

}  // namespace mcdt::estimation
