#pragma once
/// \file
/// A small dense solver for the convex box-constrained QP of a condensed linear MPC:
///
///   min  1/2 x'Hx + g'x  +  w/2 * sum_i dist(c_i'x, [lo_i, hi_i])^2
///   s.t. lb <= x <= ub                                       (H symmetric positive definite)
///
/// The box holds the inputs (hard acceleration bounds); the optional soft rows hold the
/// state limits (velocities over the horizon), penalised quadratically outside their
/// interval. Soft state limits are the usual MPC choice because hard ones can make the
/// problem infeasible (a robot already faster than the limit cannot get under it in one
/// step); with hard input bounds alone the problem is always feasible when lb <= ub.
///
/// Method: a primal-dual active-set phase (exact in a few steps on MPC problems), and
/// where it cycles, projected Newton (D. P. Bertsekas, "Projected Newton methods for optimization
/// problems with simple constraints", SIAM J. Control Optim. 20(2), 1982) with an Armijo
/// search along the projection arc. The soft rows enter as slack variables s in
/// [lo, hi] (dist(c'x, [lo, hi])^2 = min_s (c'x - s)^2), which makes the whole problem a
/// pure box QP in (x, s); on it the method ends in finitely many steps once the active
/// set is found.
///
/// \code
///   mcdt::control::BoxQp qp;
///   qp.H = H; qp.g = g; qp.lb = lb; qp.ub = ub;         // soft rows: optional
///   auto sol = mcdt::control::solve_box_qp(qp);
///   if (!sol) return sol.status();                       // lb > ub, NaN, H not SPD, sizes
///   use(sol->x);                                         // sol->kkt_residual <= tolerance
/// \endcode

#include <Eigen/Core>

#include "mcdt/status.hpp"

namespace mcdt::control {

/// Rows lo <= C x <= hi, penalised by weight/2 * (distance outside the interval)^2.
struct SoftLinearConstraints {
  Eigen::MatrixXd C;                 ///< m x n; m = 0: none
  Eigen::VectorXd lower, upper;      ///< m each; +-infinity for a one-sided row
  double weight = 0.0;               ///< >= 0
};

struct BoxQp {
  Eigen::MatrixXd H;          ///< n x n, symmetric positive definite
  Eigen::VectorXd g;          ///< n
  Eigen::VectorXd lb, ub;     ///< n each, lb <= ub; +-infinity allowed
  SoftLinearConstraints soft;
};

struct BoxQpOptions {
  /// Primal-dual active-set steps tried first (exact when they settle; 0: skip them).
  int active_set_iterations = 5;
  /// Projected Newton steps after them (always converges, more slowly).
  int max_iterations = 100;
  double tolerance = 1e-10;   ///< on kkt_residual (infinity norm of the projected gradient step)
};

struct BoxQpSolution {
  Eigen::VectorXd x;
  double objective = 0.0;
  double kkt_residual = 0.0;  ///< || x - clamp(x - grad f(x), lb, ub) ||_inf: 0 exactly at the optimum
  int iterations = 0;         ///< active-set steps plus projected-Newton steps
  bool converged = false;     ///< kkt_residual <= tolerance
};

/// Sizes agree, every number is finite (bounds may be infinite), lb <= ub, lower <= upper,
/// weight >= 0, H symmetric. The message names the first offending entry.
Status validate_box_qp(const BoxQp& qp);

/// Solves `qp` from `x0` (warm start; empty: 0), projected onto the box first, so any
/// start is allowed. Errors: what validate_box_qp refuses, and H not positive definite.
Result<BoxQpSolution> solve_box_qp(const BoxQp& qp, const Eigen::VectorXd& x0 = {},
                                   const BoxQpOptions& options = {});

/// The objective and its gradient at x (for checks and tests).
double box_qp_objective(const BoxQp& qp, const Eigen::VectorXd& x);
Eigen::VectorXd box_qp_gradient(const BoxQp& qp, const Eigen::VectorXd& x);

/// The first-order optimality measure || x - clamp(x - grad, lb, ub) ||_inf. For this
/// convex problem it is 0 exactly at the minimiser; it bounds the KKT violations: free
/// components' gradients, and bound multipliers of the wrong sign.
double box_qp_kkt_residual(const BoxQp& qp, const Eigen::VectorXd& x);

}  // namespace mcdt::control
