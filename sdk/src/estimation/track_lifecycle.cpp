#include "mcdt/estimation/track_lifecycle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "mcdt/estimation/chi_square.hpp"
#include "mcdt/estimation/kalman.hpp"

namespace mcdt::estimation {

bool TrackInitiator::may_start(const Eigen::Matrix3d& R) const {
  if (!R.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(R, Eigen::EigenvaluesOnly);
  return es.info() == Eigen::Success && es.eigenvalues().maxCoeff() <= max_sd * max_sd;
}

Result<MofNConfirmer> MofNConfirmer::create(std::size_t m, std::size_t n) {
  if (m < 1 || m > n) {
    return InvalidArgument("track confirmation: need 1 <= M <= N hits of frames, got M = " + std::to_string(m) +
                           ", N = " + std::to_string(n));
  }
  return MofNConfirmer(m, n);
}

void MofNConfirmer::record(bool hit) {
  if (frames_ >= n_) return;  // only the first N frames decide
  ++frames_;
  hits_ += hit ? 1 : 0;
}

Status GroundConsistency::validate() const {
  if (!std::isfinite(ground_z) || !(person_height_mean > 0) || !(person_height_stddev >= 0) ||
      !(ground_variance >= 0) || !std::isfinite(ground_variance) || !(gate_probability > 0 && gate_probability < 1) ||
      !(max_variance > 0)) {
    return InvalidArgument("ground consistency: need a finite ground_z, a positive height prior, ground_variance >= 0, "
                           "0 < gate_probability < 1 and max_variance > 0");
  }
  return OkStatus();
}

double GroundConsistency::nis(double z, double var_z) const {
  const double expected = ground_z + 0.5 * person_height_mean;
  const double var = std::max(var_z, 0.0) + ground_variance + 0.25 * person_height_stddev * person_height_stddev;
  if (!std::isfinite(z) || !(var > 0)) return std::numeric_limits<double>::infinity();
  return (z - expected) * (z - expected) / var;
}

bool GroundConsistency::consistent(double z, double var_z) const {
  return var_z <= max_variance && nis(z, var_z) <= chi_square_quantile(gate_probability, 1);
}

bool TrackAgreement::agree(const Eigen::Vector3d& a, const Eigen::Matrix3d& Pa, const Eigen::Vector3d& b,
                           const Eigen::Matrix3d& Pb) const {
  const Eigen::Matrix3d S = Pa + Pb + extra_variance * Eigen::Matrix3d::Identity();
  const double d2 = mahalanobis_squared<3>(Eigen::Vector3d(a - b), S);
  return std::isfinite(d2) && d2 <= chi_square_quantile(gate_probability, 3);
}

Eigen::Matrix3d DetectionAgreement::walked(double t) const {
  const double d = max_speed * std::max(0.0, t - time_);
  return d * d * Eigen::Matrix3d::Identity();
}

void DetectionAgreement::start(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double t) {
  mean_ = z;
  covariance_ = R;
  time_ = t;
}

bool DetectionAgreement::agrees(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double t) const {
  const double d2 = mahalanobis_squared<3>(Eigen::Vector3d(z - mean_), Eigen::Matrix3d(covariance_ + walked(t) + R));
  return std::isfinite(d2) && d2 <= chi_square_quantile(gate_probability, 3);
}

void DetectionAgreement::add(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double t) {
  const Eigen::Matrix3d C = covariance_ + walked(t);
  const Eigen::Matrix3d K = C * (C + R).inverse();
  mean_ += K * (z - mean_);
  covariance_ = (Eigen::Matrix3d::Identity() - K) * C;
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  time_ = std::max(time_, t);
}

Result<TrackLifecycle> TrackLifecycle::create(const TrackLifecycleOptions& o) {
  auto confirmer = MofNConfirmer::create(o.confirm_hits, o.confirm_frames);
  if (!confirmer) return confirmer.status();
  if (!(o.lost_after_s > 0) || !std::isfinite(o.lost_after_s))
    return InvalidArgument("track lifecycle: lost_after_s must be a positive number of seconds");
  return TrackLifecycle(o, *confirmer);
}

void TrackLifecycle::start() {
  ++track_id_;
  confirmer_.reset();
  confirmer_.record(true);
  status_ = TrackStatus::kTentative;
}

void TrackLifecycle::frame(bool hit) {
  if (status_ == TrackStatus::kTentative) confirmer_.record(hit);
}

void TrackLifecycle::confirm(bool checks_pass) {
  if (ready() && checks_pass) status_ = TrackStatus::kConfirmed;
}

void TrackLifecycle::remove() { status_ = TrackStatus::kSearch; }

}  // namespace mcdt::estimation
