#include "mcdt/estimation/decelerating_model.hpp"

#include <cmath>
#include <string>

namespace mcdt::estimation {

namespace {

// Dimensionless shapes of F and Q in x = lambda dt, each finite and smooth at x = 0:
//   f_pv(x) = (1 - e^-x) / x                              (F_pv = dt f_pv)
//   h_vv(x) = (1 - e^-2x) / (2x)                          (Q_vv = q dt h_vv)
//   h_pv(x) = ((1 - e^-x) - (1 - e^-2x)/2) / x^2          (Q_pv = q dt^2 h_pv)
//   h_pp(x) = (x - 2(1 - e^-x) + (1 - e^-2x)/2) / x^3     (Q_pp = q dt^3 h_pp)
// For small x the closed forms cancel catastrophically; use the Taylor series
//   1 - e^-x = sum_{n>=1} (-1)^(n+1) x^n / n!, (1 - e^-2x)/2 = sum (-1)^(n+1) 2^(n-1) x^n / n!
struct Shapes {
  double f_pv, h_vv, h_pv, h_pp;
};

Shapes shapes(double x) {
  Shapes s;
  if (x > 0.1) {
    const double a = -std::expm1(-x);       // 1 - e^-x
    const double b = -0.5 * std::expm1(-2 * x);  // (1 - e^-2x)/2
    s.f_pv = a / x;
    s.h_vv = b / x;
    s.h_pv = (a - b) / (x * x);
    s.h_pp = (x - 2 * a + b) / (x * x * x);
    return s;
  }
  // Series (18 terms; the first omitted term is below 1e-20 for x <= 0.1), with the
  // powers of x already divided out so nothing cancels or underflows.
  s = {0, 0, 0, 0};
  double inv_fact = 1.0;  // 1/n!
  double pow2 = 0.5;      // 2^(n-1)
  double x1 = 1.0, x2 = 1.0, x3 = 1.0;  // x^(n-1), x^(n-2), x^(n-3) once n reaches 1, 2, 3
  for (int n = 1; n <= 18; ++n) {
    inv_fact /= n;
    pow2 *= 2.0;
    const double sign = (n % 2 == 1) ? 1.0 : -1.0;
    s.f_pv += sign * x1 * inv_fact;
    s.h_vv += sign * pow2 * x1 * inv_fact;
    if (n >= 2) s.h_pv += sign * (1.0 - pow2) * x2 * inv_fact;
    if (n >= 3) s.h_pp += sign * (pow2 - 2.0) * x3 * inv_fact;
    x1 *= x;
    if (n >= 2) x2 *= x;
    if (n >= 3) x3 *= x;
  }
  return s;
}

}  // namespace

ExponentialDecelerationModel::ExponentialDecelerationModel(const DeceleratingModelParams& p)
    : params_(p) {
  if (std::isinf(p.velocity_decay_time)) {
    alpha_ = 1.0;
    lambda_ = 0.0;
  } else {
    lambda_ = std::log(10.0) / p.velocity_decay_time;
    alpha_ = std::exp(-lambda_);
  }
}

Result<ExponentialDecelerationModel> ExponentialDecelerationModel::create(
    const DeceleratingModelParams& p) {
  if (!(p.velocity_decay_time > 0)) {
    return InvalidArgument("decelerating model: velocity_decay_time T_v must be > 0 s (got " +
                           std::to_string(p.velocity_decay_time) + "); use +inf for constant velocity");
  }
  if (!p.velocity_noise.allFinite() || (p.velocity_noise.array() < 0).any() ||
      !p.position_noise.allFinite() || (p.position_noise.array() < 0).any()) {
    return InvalidArgument("decelerating model: noise densities must be finite and >= 0");
  }
  if (!p.initial_variance.allFinite() || !(p.initial_variance.array() > 0).all()) {
    return InvalidArgument("decelerating model: initial variances must be finite and > 0");
  }
  return ExponentialDecelerationModel(p);
}

Matrix6d ExponentialDecelerationModel::transition(double dt) const {
  const Shapes s = shapes(lambda_ * dt);
  Matrix6d F = Matrix6d::Identity();
  const double a = dt * s.f_pv;          // (alpha^dt - 1) / ln(alpha)
  const double b = std::exp(-lambda_ * dt);  // alpha^dt
  for (int i = 0; i < 3; ++i) {
    F(i, 3 + i) = a;
    F(3 + i, 3 + i) = b;
  }
  return F;
}

Matrix6d ExponentialDecelerationModel::process_noise(double dt) const {
  const Shapes s = shapes(lambda_ * dt);
  Matrix6d Q = Matrix6d::Zero();
  for (int i = 0; i < 3; ++i) {
    const double q = params_.velocity_noise[i];
    Q(i, i) = q * dt * dt * dt * s.h_pp + params_.position_noise[i] * dt;
    Q(i, 3 + i) = Q(3 + i, i) = q * dt * dt * s.h_pv;
    Q(3 + i, 3 + i) = q * dt * s.h_vv;
  }
  return Q;
}

Status ExponentialDecelerationModel::predict(PersonState& s, double t) const {
  const double dt = t - s.time;
  if (!std::isfinite(t) || !(dt >= 0)) {
    return InvalidArgument("decelerating model: cannot predict from t = " +
                           std::to_string(s.time) + " back to t = " + std::to_string(t) +
                           " (late data goes through OutOfSequenceFilter)");
  }
  if (dt == 0) return OkStatus();
  // F has the block form [I aI; 0 bI]: apply it without full 6x6 products.
  const Shapes sh = shapes(lambda_ * dt);
  const double a = dt * sh.f_pv, b = std::exp(-lambda_ * dt);
  s.mean.head<3>() += a * s.mean.tail<3>();
  s.mean.tail<3>() *= b;
  const Matrix6d& P = s.covariance;
  const Eigen::Matrix3d Ppp = P.topLeftCorner<3, 3>(), Ppv = P.topRightCorner<3, 3>(),
                        Pvv = P.bottomRightCorner<3, 3>();
  Matrix6d Pn;
  Pn.topLeftCorner<3, 3>() = Ppp + a * (Ppv + Ppv.transpose()) + a * a * Pvv;
  Pn.topRightCorner<3, 3>() = b * (Ppv + a * Pvv);
  Pn.bottomLeftCorner<3, 3>() = Pn.topRightCorner<3, 3>().transpose();
  Pn.bottomRightCorner<3, 3>() = b * b * Pvv;
  for (int i = 0; i < 3; ++i) {
    const double q = params_.velocity_noise[i];
    Pn(i, i) += q * dt * dt * dt * sh.h_pp + params_.position_noise[i] * dt;
    Pn(i, 3 + i) += q * dt * dt * sh.h_pv;
    Pn(3 + i, i) += q * dt * dt * sh.h_pv;
    Pn(3 + i, 3 + i) += q * dt * sh.h_vv;
  }
  s.covariance = 0.5 * (Pn + Pn.transpose());
  s.time = t;
  return OkStatus();
}

PersonState ExponentialDecelerationModel::initial_state(const Eigen::Vector3d& p, double t) const {
  PersonState s;
  s.mean << p, Eigen::Vector3d::Zero();
  s.covariance = params_.initial_variance.asDiagonal();
  s.time = t;
  return s;
}

}  // namespace mcdt::estimation
