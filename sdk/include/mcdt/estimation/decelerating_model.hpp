#pragma once
/// \file
/// The exponentially decelerating motion model of the person (paper Sec. III-B,
/// METHOD.md Steps 4-7).
///
/// Continuous time, per axis:  dp/dt = v,  dv/dt = -lambda v + w(t),  w white with
/// spectral density q (velocity variance added per second, m^2/s^3). The velocity decays
/// to 10 % in T_v seconds:  alpha = 0.1^(1/T_v) = exp(-lambda), lambda = ln(10) / T_v.
///
/// Exact discretisation over dt (x = lambda dt):
///
///     v' = alpha^dt v
///     p' = p + v (alpha^dt - 1) / ln(alpha)
///     F  = [ I  a I ; 0  b I ],   a = (1 - e^-x) / lambda,  b = e^-x
///     Q_vv = q dt     (1 - e^-2x) / (2x)
///     Q_pv = q dt^2   ((1 - e^-x) - (1 - e^-2x)/2) / x^2
///     Q_pp = q dt^3   (x - 2 (1 - e^-x) + (1 - e^-2x)/2) / x^3   + q_pos dt
///
/// i.e. the velocity noise integrated through the model (for x -> 0 these become the
/// constant-velocity q dt, q dt^2/2, q dt^3/3; evaluated by series near 0 so they are
/// accurate for any dt). q_pos (default 0) is an optional extra position random walk.
/// Without measurements the mean comes to rest at p + v / lambda while the position
/// covariance keeps growing (linearly, ultimately) and the velocity variance settles at
/// q / (2 lambda): the ROI grows around the last position.
///
/// \code
///   mcdt::estimation::ExponentialDecelerationModel model;    // T_v = 3 s, q = .5/.5/.1
///   auto s = model.initial_state(z, t0);                     // P0 = diag(100,100,10,1,1,.5)
///   MCDT_RETURN_IF_ERROR(model.predict(s, t1));
/// \endcode

#include <Eigen/Core>

#include "mcdt/estimation/gaussian_state.hpp"
#include "mcdt/status.hpp"

namespace mcdt::estimation {

struct DeceleratingModelParams {
  /// T_v: seconds for the velocity to decay to 10 %. +inf gives constant velocity.
  double velocity_decay_time = 3.0;
  /// q per axis (x, y, z), m^2/s^3: velocity variance added per second.
  Eigen::Vector3d velocity_noise{0.5, 0.5, 0.1};
  /// Optional position random walk per axis, m^2/s (reference: 0).
  Eigen::Vector3d position_noise{0.0, 0.0, 0.0};
  /// Initial covariance diag (variances): position 100/100/10 m^2, velocity 1/1/0.5.
  Vector6d initial_variance = (Vector6d() << 100, 100, 10, 1, 1, 0.5).finished();
};

class ExponentialDecelerationModel {
 public:
  /// Parameters are not checked here; use create() for untrusted input.
  explicit ExponentialDecelerationModel(const DeceleratingModelParams& params = {});

  /// Checks T_v > 0 (inf allowed) and finite non-negative noises.
  static Result<ExponentialDecelerationModel> create(const DeceleratingModelParams& params);

  const DeceleratingModelParams& params() const { return params_; }
  double alpha() const { return alpha_; }    ///< 0.1^(1/T_v)
  double lambda() const { return lambda_; }  ///< -ln(alpha), 1/s

  /// F(dt), dt >= 0.
  Matrix6d transition(double dt) const;
  /// Q(dt), dt >= 0.
  Matrix6d process_noise(double dt) const;

  /// Predicts `s` to time t (t >= s.time; InvalidArgument otherwise or on NaN).
  Status predict(PersonState& s, double t) const;

  /// A state at position `p` (velocity 0) with the initial covariance.
  PersonState initial_state(const Eigen::Vector3d& p, double t) const;

 private:
  DeceleratingModelParams params_;
  double alpha_ = 0, lambda_ = 0;
};

}  // namespace mcdt::estimation
