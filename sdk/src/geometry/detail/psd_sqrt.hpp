#pragma once
// Square root L (L L^T = C) of a symmetric PSD matrix: Cholesky when definite, else from
// the eigen decomposition with negative round-off clipped to zero.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace mcdt::geometry::detail {

template <int N>
Eigen::Matrix<double, N, N> psd_sqrt(const Eigen::Matrix<double, N, N>& C) {
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(C);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(C);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

}  // namespace mcdt::geometry::detail
