#include "mcdt/estimation/pose_bias.hpp"

#include <cmath>
#include <string>

#include "mcdt/estimation/covariance.hpp"

namespace mcdt::estimation {

PoseBiasFilter::PoseBiasFilter(const PoseBiasParams& params) : params_(params) {
  lambda_ = std::isfinite(params_.decay_time) ? std::log(10.0) / params_.decay_time : 0.0;
  reset(0.0);
}

Result<PoseBiasFilter> PoseBiasFilter::create(const PoseBiasParams& p) {
  if (std::isnan(p.decay_time) || !(p.decay_time > 0)) {
    return InvalidArgument("PoseBiasFilter: decay_time must be > 0 s (inf: no decay), got " +
                           std::to_string(p.decay_time));
  }
  if (!p.process_noise.allFinite() || (p.process_noise.array() < 0).any()) {
    return InvalidArgument("PoseBiasFilter: process_noise must be finite and >= 0 (m^2/s)");
  }
  if (!p.initial_variance.allFinite() || !(p.initial_variance.array() > 0).all()) {
    return InvalidArgument("PoseBiasFilter: initial_variance must be finite and > 0 (m^2)");
  }
  return PoseBiasFilter(p);
}

void PoseBiasFilter::reset(double t) {
  state_.mean.setZero();
  state_.covariance = params_.initial_variance.asDiagonal();
  state_.time = t;
  updates_ = 0;
}

Status PoseBiasFilter::predict(double t) {
  if (!std::isfinite(t)) return InvalidArgument("PoseBiasFilter::predict: time is NaN/inf");
  const double dt = t - state_.time;
  if (!(dt > 0)) return OkStatus();
  const double b = std::exp(-lambda_ * dt);
  // q (1 - b^2) / (2 lambda), written as q dt (1 - e^-2x) / (2x), x = lambda dt, with a
  // series near x = 0 so T_o = inf (lambda = 0) gives the random walk q dt.
  const double x2 = 2.0 * lambda_ * dt;
  const double shape = x2 < 1e-6 ? 1.0 - 0.5 * x2 + x2 * x2 / 6.0 : -std::expm1(-x2) / x2;
  state_.mean *= b;
  Eigen::Matrix3d P = b * b * state_.covariance;
  P.diagonal() += params_.process_noise * dt * shape;
  state_.covariance = 0.5 * (P + P.transpose());
  state_.time = t;
  return OkStatus();
}

namespace {

Status check_inputs(const Eigen::Vector3d& z, const Eigen::Matrix3d& R_z, const Eigen::Vector3d& p,
                    const Eigen::Matrix3d& P_pp, const Eigen::Vector3d& applied) {
  if (!z.allFinite() || !p.allFinite() || !applied.allFinite()) {
    return InvalidArgument("PoseBiasFilter: z, p or the applied offset has a NaN/inf entry");
  }
  MCDT_RETURN_IF_ERROR(check_covariance(R_z, "PoseBiasFilter: measurement covariance R_z"));
  MCDT_RETURN_IF_ERROR(check_covariance(P_pp, "PoseBiasFilter: fused position covariance P_pp"));
  return OkStatus();
}

}  // namespace

Result<UpdateReport<3>> PoseBiasFilter::update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R_z,
                                               const Eigen::Vector3d& p, const Eigen::Matrix3d& P_pp,
                                               const Eigen::Vector3d& applied,
                                               const ChiSquareGate* gate) {
  MCDT_RETURN_IF_ERROR(check_inputs(z, R_z, p, P_pp, applied));
  const Eigen::Vector3d observed = applied + (z - p);  // o ~ z_raw - p
  const Eigen::Matrix3d R = P_pp + R_z;
  auto rep = kalman_update<3, 3>(state_, observed, R, Eigen::Matrix3d::Identity(), gate);
  if (rep && rep->accepted) ++updates_;
  return rep;
}

Result<double> PoseBiasFilter::nis(const Eigen::Vector3d& z, const Eigen::Matrix3d& R_z,
                                   const Eigen::Vector3d& p, const Eigen::Matrix3d& P_pp,
                                   const Eigen::Vector3d& applied) const {
  MCDT_RETURN_IF_ERROR(check_inputs(z, R_z, p, P_pp, applied));
  const Eigen::Vector3d y = applied + (z - p) - state_.mean;
  const double d2 = mahalanobis_squared<3>(y, state_.covariance + P_pp + R_z);
  if (!std::isfinite(d2)) {
    return InvalidArgument("PoseBiasFilter: innovation covariance P_oo + P_pp + R_z is not positive definite");
  }
  return d2;
}

namespace {

/// The offset's box measurement linearised at `offset`: the box predicted with the camera
/// moved back by the part of the offset not yet applied (true = corrected - (o - applied)).
Result<Linearisation<3, 3>> box_residual(const geometry::BoxObservation& obs, const Eigen::Vector3d& p,
                                 const Eigen::Matrix3d& P_pp, const Eigen::Vector3d& applied,
                                 const Eigen::Vector3d& offset) {
  if (!p.allFinite() || !applied.allFinite()) {
    return InvalidArgument("PoseBiasFilter: p or the applied offset has a NaN/inf entry");
  }
  MCDT_RETURN_IF_ERROR(check_covariance(P_pp, "PoseBiasFilter: reference position covariance P_pp"));
  geometry::BoxObservation shifted = obs;
  shifted.pose.pose.position -= offset - applied;
  if (shifted.linearization_pose) shifted.linearization_pose->position -= offset - applied;
  geometry::BoxPredictionOptions options;
  options.pose_noise = geometry::PoseNoise::kWithoutAppliedOffset;
  options.centroid_covariance = &P_pp;  // the reference's error is nuisance here
  auto pred = geometry::predict_box(shifted, p, options);
  if (!pred) return pred.status().with_context("PoseBiasFilter");
  // h depends on P - camera and camera = corrected - (o - applied): dh/do = dh/dP.
  return Linearisation<3, 3>{pred->innovation(), pred->d_centroid, pred->noise};
}

}  // namespace

Result<UpdateReport<3>> PoseBiasFilter::update_box(const geometry::BoxObservation& obs, const Eigen::Vector3d& p,
                                                   const Eigen::Matrix3d& P_pp, const Eigen::Vector3d& applied,
                                                   const ChiSquareGate* gate) {
  // Iterated: a wide prior (the first updates) is relinearised at its own update.
  auto linearise = [&](const Eigen::Vector3d& o) { return box_residual(obs, p, P_pp, applied, o); };
  auto rep = iterated_ekf_update<3, 3>(state_, linearise, gate);
  if (rep && rep->accepted) ++updates_;
  return rep;
}

Result<double> PoseBiasFilter::nis_box(const geometry::BoxObservation& obs, const Eigen::Vector3d& p,
                                       const Eigen::Matrix3d& P_pp, const Eigen::Vector3d& applied) const {
  auto r = box_residual(obs, p, P_pp, applied, state_.mean);
  if (!r) return r.status();
  const double d2 = mahalanobis_squared<3>(r->innovation, r->H * state_.covariance * r->H.transpose() + r->R);
  if (!std::isfinite(d2)) return InvalidArgument("PoseBiasFilter: box innovation covariance is not positive definite");
  return d2;
}

}  // namespace mcdt::estimation
