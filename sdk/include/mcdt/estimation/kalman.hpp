#pragma once
/// \file
/// Kalman predict and update (Joseph form), fixed-size or dynamic.
///
///     predict:  x <- F x,  P <- F P F^T + Q
///     update:   y = z - H x,  S = H P H^T + R,  K = P H^T S^-1
///               x <- x + K y,  P <- (I - K H) P (I - K H)^T + K R K^T   (Joseph)
///
/// The Joseph form keeps P symmetric positive semi-definite for any gain, which the
/// short form (I - K H) P does not under round-off. P is re-symmetrised after each step.
///
/// \code
///   mcdt::estimation::PersonState s = ...;
///   auto r = mcdt::estimation::update_position(s, z, R, &gate);
///   if (!r) return r.status();       // S not positive definite, NaN input
///   if (!r->accepted) ++gated;       // outside the chi-square gate: s unchanged
/// \endcode

#include <algorithm>
#include <limits>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "mcdt/estimation/chi_square.hpp"
#include "mcdt/estimation/gaussian_state.hpp"
#include "mcdt/status.hpp"

namespace mcdt::estimation {

/// What one update saw.
template <int M>
struct UpdateReport {
  Eigen::Matrix<double, M, 1> innovation;  ///< y = z - H x
  Eigen::Matrix<double, M, M> S;           ///< innovation covariance
  double nis = 0;                          ///< y^T S^-1 y
  bool accepted = true;                    ///< false: rejected by the gate, state unchanged
};

/// x <- F x, P <- F P F^T + Q, time <- t.
template <int N>
void kalman_predict(GaussianState<N>& s, const typename GaussianState<N>::Matrix& F,
                    const typename GaussianState<N>::Matrix& Q, double t) {
  s.mean = F * s.mean;
  typename GaussianState<N>::Matrix P = F * s.covariance * F.transpose() + Q;
  s.covariance = 0.5 * (P + P.transpose());
  s.time = t;
}

/// EKF update from an innovation y (= z - h(x), computed by the caller at the linearisation
/// point), its noise R and the Jacobian H = dh/dx, Joseph form. `gate` (optional) rejects by
/// NIS, leaving the state unchanged.
template <int N, int M>
Result<UpdateReport<M>> ekf_update(GaussianState<N>& s, const Eigen::Matrix<double, M, 1>& innovation,
                                   const Eigen::Matrix<double, M, M>& R,
                                   const Eigen::Matrix<double, M, N>& H,
                                   const ChiSquareGate* gate = nullptr) {
  if (!innovation.allFinite() || !R.allFinite() || !H.allFinite()) {
    return InvalidArgument("kalman update: z, R or H has a NaN/inf entry");
  }
  UpdateReport<M> rep;
  rep.innovation = innovation;
  const Eigen::Matrix<double, N, M> PHt = s.covariance * H.transpose();
  rep.S = H * PHt + R;
  Eigen::LLT<Eigen::Matrix<double, M, M>> llt(rep.S);
  if (llt.info() != Eigen::Success) {
    return InvalidArgument(
        "kalman update: innovation covariance S = H P H^T + R is not positive definite; "
        "check that R is a PSD covariance in the units of z");
  }
  rep.nis = rep.innovation.dot(llt.solve(rep.innovation));
  if (gate != nullptr && !gate->accepts(rep.nis)) {
    rep.accepted = false;
    return rep;
  }
  // K = P H^T S^-1  <=>  K^T = S^-1 (P H^T)^T
  const Eigen::Matrix<double, N, M> K = llt.solve(PHt.transpose()).transpose();
  s.mean += K * rep.innovation;
  using MatN = typename GaussianState<N>::Matrix;
  MatN A = -K * H;
  A.diagonal().array() += 1.0;
  MatN P = A * s.covariance * A.transpose() + K * R * K.transpose();
  s.covariance = 0.5 * (P + P.transpose());
  return rep;
}

/// One linearisation of a measurement function at a state mean: the innovation y - h(x),
/// the Jacobian H = dh/dx there and the measurement noise R.
template <int N, int M>
struct Linearisation {
  Eigen::Matrix<double, M, 1> innovation;
  Eigen::Matrix<double, M, N> H;
  Eigen::Matrix<double, M, M> R;
};

/// Iterated EKF (Gauss-Newton on the MAP cost): from the prior x0, P,
///     x_{i+1} = x0 + K_i (y - h(x_i) - H_i (x0 - x_i)),
/// until the step is below `tolerance` or `max_iterations` are done (1 = plain EKF); the
/// covariance is the Joseph form at the last linearisation, the gate and the reported NIS
/// those of the first. `linearise(mean)` returns Result<Linearisation<N, M>>. On failure
/// or rejection `s` is unchanged.
template <int N, int M, class Linearise>
Result<UpdateReport<M>> iterated_ekf_update(GaussianState<N>& s, Linearise&& linearise,
                                            const ChiSquareGate* gate = nullptr, int max_iterations = 4,
                                            double tolerance = 1e-4) {
  const GaussianState<N> prior = s;
  GaussianState<N> it = prior;
  std::optional<UpdateReport<M>> first;
  for (int i = 0; i < std::max(1, max_iterations); ++i) {
    Result<Linearisation<N, M>> lin = linearise(it.mean);
    if (!lin) return lin.status();
    const Eigen::Matrix<double, M, 1> y = lin->innovation - lin->H * (prior.mean - it.mean);
    GaussianState<N> next = prior;
    auto rep = ekf_update<N, M>(next, y, lin->R, lin->H, first ? nullptr : gate);
    if (!rep) return rep.status();
    if (!first) {
      first = *rep;
      if (!rep->accepted) return *rep;
    }
    const double step = (next.mean - it.mean).norm();
    it = next;
    if (step < tolerance) break;
  }
  s = it;
  return *first;
}

/// Generic linear update z = H x + e, Joseph form. `gate` (optional) rejects by NIS.
template <int N, int M>
Result<UpdateReport<M>> kalman_update(GaussianState<N>& s, const Eigen::Matrix<double, M, 1>& z,
                                      const Eigen::Matrix<double, M, M>& R,
                                      const Eigen::Matrix<double, M, N>& H,
                                      const ChiSquareGate* gate = nullptr) {
  if (!z.allFinite() || !H.allFinite()) {
    return InvalidArgument("kalman_update: z, R or H has a NaN/inf entry");
  }
  return ekf_update<N, M>(s, Eigen::Matrix<double, M, 1>(z - H * s.mean), R, H, gate);
}

/// The person tracker's update with a world position measurement: H = [I_3 0].
/// Same as kalman_update with that H, specialised for speed.
Result<UpdateReport<3>> update_position(PersonState& s, const Eigen::Vector3d& z,
                                        const Eigen::Matrix3d& R,
                                        const ChiSquareGate* gate = nullptr);

/// Squared Mahalanobis distance e^T P^-1 e (NEES when e = estimate - truth); NaN when P
/// is not positive definite.
template <int N>
double mahalanobis_squared(const Eigen::Matrix<double, N, 1>& e,
                           const Eigen::Matrix<double, N, N>& P) {
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return e.dot(llt.solve(e));
}

}  // namespace mcdt::estimation
