#include "mcdt/control/double_integrator_mpc.hpp"

#include <cmath>
#include <string>


namespace mcdt::control {

Result<DoubleIntegratorMpc> DoubleIntegratorMpc::create(const DoubleIntegratorMpcParams& p) {
  if (!(p.dt > 0.0) || !std::isfinite(p.dt)) return InvalidArgument("mpc dt must be > 0, got " + std::to_string(p.dt));
  if (p.steps < 1 || p.steps > 200) return InvalidArgument("mpc steps must be in [1, 200], got " + std::to_string(p.steps));
  for (double w : {p.position_weight, p.velocity_weight, p.velocity_limit_weight})
    if (!(w >= 0.0) || !std::isfinite(w)) return InvalidArgument("mpc weights must be finite and >= 0");
  if (p.position_weight == 0.0 && p.velocity_weight == 0.0)
    return InvalidArgument("mpc position_weight and velocity_weight are both 0: nothing to track");
  if (!(p.acceleration_weight > 0.0) || !std::isfinite(p.acceleration_weight))
    return InvalidArgument("mpc acceleration_weight must be > 0 (strictly convex QP), got " +
                           std::to_string(p.acceleration_weight));
  DoubleIntegratorMpc mpc;
  mpc.params_ = p;
  const int n = p.steps;
  mpc.position_map_ = Eigen::MatrixXd::Zero(n, n);
  mpc.velocity_map_ = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k <= n; ++k)
    for (int j = 0; j < k; ++j) {
      // a_j acts for the steps j..k-1: dt^2/2 in its own step, then dt^2 per later step.
      mpc.position_map_(k - 1, j) = p.dt * p.dt * (k - j - 0.5);
      mpc.velocity_map_(k - 1, j) = p.dt;
    }
  mpc.hessian_ = p.position_weight * mpc.position_map_.transpose() * mpc.position_map_ +
                 p.velocity_weight * mpc.velocity_map_.transpose() * mpc.velocity_map_ +
                 p.acceleration_weight * Eigen::MatrixXd::Identity(n, n);
  return mpc;
}

Result<BoxQp> DoubleIntegratorMpc::problem(const AxisState& s, const Eigen::VectorXd& r, const Eigen::VectorXd& w,
                                           const AxisLimits& limits) const {
  const int n = params_.steps;
  if (r.size() != n || w.size() != n)
    return InvalidArgument("mpc references need " + std::to_string(n) + " steps, got " + std::to_string(r.size()) +
                           " positions and " + std::to_string(w.size()) + " velocities");
  if (!std::isfinite(s.position) || !std::isfinite(s.velocity) || !r.allFinite() || !w.allFinite())
    return InvalidArgument("mpc state or reference is not finite");
  if (!(limits.max_acceleration > 0.0) || !(limits.max_velocity > 0.0))
    return InvalidArgument("mpc limits must be > 0 (max_acceleration " + std::to_string(limits.max_acceleration) +
                           ", max_velocity " + std::to_string(limits.max_velocity) + ")");
  BoxQp qp;
  qp.H = hessian_;
  qp.g = params_.position_weight * position_map_.transpose() * (free_position(s) - r) +
         params_.velocity_weight * velocity_map_.transpose() * (Eigen::VectorXd::Constant(n, s.velocity) - w);
  qp.lb = Eigen::VectorXd::Constant(n, -limits.max_acceleration);
  qp.ub = Eigen::VectorXd::Constant(n, limits.max_acceleration);
  qp.soft.C = velocity_map_;
  qp.soft.lower = Eigen::VectorXd::Constant(n, -limits.max_velocity - s.velocity);
  qp.soft.upper = Eigen::VectorXd::Constant(n, limits.max_velocity - s.velocity);
  qp.soft.weight = params_.velocity_limit_weight;
  return qp;
}

Eigen::VectorXd DoubleIntegratorMpc::free_position(const AxisState& s) const {
  const int n = params_.steps;
  return Eigen::VectorXd::Constant(n, s.position) + params_.dt * s.velocity * Eigen::VectorXd::LinSpaced(n, 1.0, n);
}

Result<AxisPlan> DoubleIntegratorMpc::plan(const AxisState& s, const Eigen::VectorXd& r, const Eigen::VectorXd& w,
                                           const AxisLimits& limits, const Eigen::VectorXd& warm) const {
  auto qp = problem(s, r, w, limits);
  if (!qp) return qp.status();
  const int n = params_.steps;
  BoxQpOptions options;
  options.tolerance = 1e-9;
  auto sol = solve_box_qp(*qp, warm.size() == n ? warm : Eigen::VectorXd(), options);
  if (!sol) return sol.status();
  AxisPlan plan;
  plan.acceleration = sol->x;
  plan.position = free_position(s) + position_map_ * sol->x;
  plan.velocity = Eigen::VectorXd::Constant(n, s.velocity) + velocity_map_ * sol->x;
  plan.iterations = sol->iterations;
  return plan;
}

}  // namespace mcdt::control
