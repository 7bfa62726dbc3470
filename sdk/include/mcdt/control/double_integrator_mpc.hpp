#pragma once
/// \file
/// Linear MPC of one axis of a double integrator (position p, velocity v, acceleration
/// input a), condensed into the box QP of box_qp.hpp.
///
/// Model, step dt:  p+ = p + dt v + dt^2/2 a,   v+ = v + dt a.
/// Cost over steps k = 1..N (a_0..a_{N-1} the decision variables):
///
///   1/2 sum_k [ q_p (p_k - r_k)^2 + q_v (v_k - w_k)^2 ] + 1/2 r_a sum_j a_j^2
///
/// with the reference positions r_k and velocities w_k. Hard bounds |a_j| <= a_max; the
/// velocity limit |v_k| <= v_max is a soft row (weight `velocity_limit_weight`): a hard
/// one is infeasible whenever the robot starts faster than the limit allows it to brake.
/// The axes of the reference controller are independent (per-axis bounds, diagonal
/// weights), so a 3D plan is three of these.
///
/// \code
///   auto mpc = mcdt::control::DoubleIntegratorMpc::create({});   // dt 0.1 s, 16 steps
///   auto plan = mpc->plan({p0, v0}, r, w, {5.0, 3.0});          // r, w: N entries each
///   double v_cmd = plan->velocity[0];                              // after one step
/// \endcode

#include <Eigen/Core>

#include "mcdt/control/box_qp.hpp"
#include "mcdt/status.hpp"

namespace mcdt::control {

struct DoubleIntegratorMpcParams {
  double dt = 0.1;                        ///< s
  int steps = 16;                         ///< horizon N
  double position_weight = 1.0;           ///< q_p, 1/m^2
  double velocity_weight = 0.3;           ///< q_v, s^2/m^2
  double acceleration_weight = 0.02;      ///< r_a, s^4/m^2
  double velocity_limit_weight = 1000.0;  ///< soft velocity-limit row weight
};

struct AxisState {
  double position = 0.0;
  double velocity = 0.0;
};

struct AxisLimits {
  double max_acceleration = 5.0;  ///< > 0, m/s^2
  double max_velocity = 3.0;      ///< > 0, m/s
};

struct AxisPlan {
  Eigen::VectorXd acceleration;  ///< a_0 .. a_{N-1}
  Eigen::VectorXd position;      ///< p_1 .. p_N
  Eigen::VectorXd velocity;      ///< v_1 .. v_N
  int iterations = 0;            ///< of the QP solver
};

class DoubleIntegratorMpc {
 public:
  /// Checks the parameters (dt > 0, steps in [1, 200], weights >= 0 with q_p or q_v > 0,
  /// r_a > 0 so that the QP is strictly convex) and builds the condensed matrices once.
  static Result<DoubleIntegratorMpc> create(const DoubleIntegratorMpcParams& params);

  /// Plans from `state` toward the references (N entries each). `warm`: a previous
  /// acceleration sequence (e.g. shifted by one step), or empty. Errors: non-finite
  /// inputs, limits not > 0, wrong sizes, and what the solver refuses.
  Result<AxisPlan> plan(const AxisState& state, const Eigen::VectorXd& reference_position,
                        const Eigen::VectorXd& reference_velocity, const AxisLimits& limits,
                        const Eigen::VectorXd& warm = {}) const;

  /// The condensed QP that plan() solves (for benchmarks and other solvers); the same
  /// checks as plan().
  Result<BoxQp> problem(const AxisState& state, const Eigen::VectorXd& reference_position,
                        const Eigen::VectorXd& reference_velocity, const AxisLimits& limits) const;

  const DoubleIntegratorMpcParams& params() const { return params_; }

 private:
  Eigen::VectorXd free_position(const AxisState& state) const;  ///< p_k with a = 0

  DoubleIntegratorMpcParams params_;
  Eigen::MatrixXd position_map_;  ///< p = p0 + k dt v0 + position_map_ a
  Eigen::MatrixXd velocity_map_;  ///< v = v0 + velocity_map_ a
  Eigen::MatrixXd hessian_;       ///< q_p Bp'Bp + q_v Bv'Bv + r_a I
};

}  // namespace mcdt::control
