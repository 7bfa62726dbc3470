#include "mcdt/control/box_qp.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

namespace mcdt::control {

namespace {

bool finite_or_inf(double v) { return !std::isnan(v); }

Status check_vector(const Eigen::VectorXd& v, Eigen::Index n, const char* name, bool allow_inf) {
  if (v.size() != n)
    return InvalidArgument(std::string(name) + " has " + std::to_string(v.size()) + " entries, expected " +
                           std::to_string(n));
  for (Eigen::Index i = 0; i < n; ++i)
    if (allow_inf ? !finite_or_inf(v[i]) : !std::isfinite(v[i]))
      return InvalidArgument(std::string(name) + "[" + std::to_string(i) + "] is not " +
                             (allow_inf ? "a number" : "finite"));
  return OkStatus();
}

Status check_interval(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const char* lo_name, const char* hi_name) {
  for (Eigen::Index i = 0; i < lo.size(); ++i)
    if (lo[i] > hi[i])
      return InvalidArgument("infeasible bounds: " + std::string(lo_name) + "[" + std::to_string(i) +
                             "] = " + std::to_string(lo[i]) + " > " + hi_name + "[" + std::to_string(i) +
                             "] = " + std::to_string(hi[i]));
  return OkStatus();
}

/// Signed distance of each soft row outside its interval (0 inside).
Eigen::VectorXd soft_violation(const SoftLinearConstraints& s, const Eigen::VectorXd& x) {
  if (s.C.rows() == 0) return {};
  const Eigen::VectorXd cx = s.C * x;
  return (cx - s.upper).cwiseMax(0.0) + (cx - s.lower).cwiseMin(0.0);
}

Eigen::VectorXd clamp(const Eigen::VectorXd& x, const BoxQp& qp) { return x.cwiseMax(qp.lb).cwiseMin(qp.ub); }

/// y_F solving H_FF y_F = rhs_F for the free entries F (Cholesky of that block).
Result<Eigen::VectorXd> solve_free_block(const Eigen::MatrixXd& H, const std::vector<Eigen::Index>& free,
                                         const Eigen::VectorXd& rhs) {
  Eigen::LLT<Eigen::MatrixXd> llt(H(free, free));
  if (llt.info() != Eigen::Success) return InvalidArgument("H is not positive definite");
  return Eigen::VectorXd(llt.solve(rhs(free)));
}

/// Projected Newton direction of a problem without soft rows: Newton on the free
/// components, scaled gradient on the components held at a bound that the gradient
/// pushes outward (the binding set).
Result<Eigen::VectorXd> newton_direction(const BoxQp& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& grad,
                                         double eps) {
  Eigen::VectorXd dir(x.size());
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const bool binding = (x[i] <= qp.lb[i] + eps && grad[i] > 0) || (x[i] >= qp.ub[i] - eps && grad[i] < 0);
    if (binding)
      dir[i] = -grad[i] / qp.H(i, i);
    else
      free.push_back(i);
  }
  if (free.empty()) return dir;
  auto step = solve_free_block(qp.H, free, -grad);
  if (!step) return step.status();
  dir(free) = *step;
  return dir;
}

}  // namespace

Status validate_box_qp(const BoxQp& qp) {
  const Eigen::Index n = qp.g.size();
  if (qp.H.rows() != n || qp.H.cols() != n)
    return InvalidArgument("H is " + std::to_string(qp.H.rows()) + "x" + std::to_string(qp.H.cols()) +
                           ", expected " + std::to_string(n) + "x" + std::to_string(n) + " (the size of g)");
  if (!qp.H.allFinite()) return InvalidArgument("H has a non-finite entry");
  const double scale = std::max(1.0, qp.H.cwiseAbs().maxCoeff());
  if ((qp.H - qp.H.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return InvalidArgument("H is not symmetric");
  MCDT_RETURN_IF_ERROR(check_vector(qp.g, n, "g", false));
  MCDT_RETURN_IF_ERROR(check_vector(qp.lb, n, "lb", true));
  MCDT_RETURN_IF_ERROR(check_vector(qp.ub, n, "ub", true));
  MCDT_RETURN_IF_ERROR(check_interval(qp.lb, qp.ub, "lb", "ub"));
  const SoftLinearConstraints& s = qp.soft;
  if (s.C.rows() == 0) return OkStatus();
  if (s.C.cols() != n)
    return InvalidArgument("soft.C has " + std::to_string(s.C.cols()) + " columns, expected " + std::to_string(n));
  if (!s.C.allFinite()) return InvalidArgument("soft.C has a non-finite entry");
  MCDT_RETURN_IF_ERROR(check_vector(s.lower, s.C.rows(), "soft.lower", true));
  MCDT_RETURN_IF_ERROR(check_vector(s.upper, s.C.rows(), "soft.upper", true));
  MCDT_RETURN_IF_ERROR(check_interval(s.lower, s.upper, "soft.lower", "soft.upper"));
  if (!(s.weight >= 0.0) || !std::isfinite(s.weight)) return InvalidArgument("soft.weight must be finite and >= 0");
  return OkStatus();
}

double box_qp_objective(const BoxQp& qp, const Eigen::VectorXd& x) {
  double f = 0.5 * x.dot(qp.H * x) + qp.g.dot(x);
  if (qp.soft.C.rows() > 0) f += 0.5 * qp.soft.weight * soft_violation(qp.soft, x).squaredNorm();
  return f;
}

Eigen::VectorXd box_qp_gradient(const BoxQp& qp, const Eigen::VectorXd& x) {
  Eigen::VectorXd grad = qp.H * x + qp.g;
  if (qp.soft.C.rows() > 0) grad.noalias() += qp.soft.weight * qp.soft.C.transpose() * soft_violation(qp.soft, x);
  return grad;
}

double box_qp_kkt_residual(const BoxQp& qp, const Eigen::VectorXd& x) {
  return (x - clamp(x - box_qp_gradient(qp, x), qp)).lpNorm<Eigen::Infinity>();
}

namespace {

/// The soft rows as slack variables: dist(Cx, [lo, hi])^2 = min over s in [lo, hi] of
/// |Cx - s|^2, so the problem is the pure box QP in (x, s) with the Hessian
/// [H + w C'C, -w C'; -w C, w I] (positive definite when H is and w > 0). The generalized
/// Newton method on the kinked objective itself converges slowly (each step sees only
/// the rows violated where it starts); on the lifted QP projected Newton ends finitely.
BoxQp lift_soft_rows(const BoxQp& qp) {
  const Eigen::Index n = qp.g.size(), m = qp.soft.C.rows();
  const double w = qp.soft.weight;
  BoxQp out;
  out.H.resize(n + m, n + m);
  out.H.topLeftCorner(n, n) = qp.H + w * qp.soft.C.transpose() * qp.soft.C;
  out.H.topRightCorner(n, m) = -w * qp.soft.C.transpose();
  out.H.bottomLeftCorner(m, n) = -w * qp.soft.C;
  out.H.bottomRightCorner(m, m) = w * Eigen::MatrixXd::Identity(m, m);
  out.g.resize(n + m);
  out.g << qp.g, Eigen::VectorXd::Zero(m);
  out.lb.resize(n + m);
  out.lb << qp.lb, qp.soft.lower;
  out.ub.resize(n + m);
  out.ub << qp.ub, qp.soft.upper;
  return out;
}

/// Primal-dual active set (M. Hintermueller, K. Ito, K. Kunisch, "The primal-dual active
/// set strategy as a semismooth Newton method", SIAM J. Optim. 13(3), 2002): guess the
/// active bounds from x - grad / diag(H), solve for the free entries with the others at their
/// bounds, repeat until the guess repeats, which is then the exact KKT point. Usually a
/// handful of steps on MPC problems, but it can cycle on general H: `x` is then left at
/// the last (clamped) iterate and false returned, for projected Newton to finish.
Result<bool> primal_dual_active_set(const BoxQp& qp, Eigen::VectorXd& x, int max_iterations, int& iterations) {
  const Eigen::Index n = x.size();
  Eigen::VectorXi state = Eigen::VectorXi::Constant(n, 2), previous;  // -1 lower, +1 upper, 0 free
  for (int it = 0; it < max_iterations; ++it, ++iterations) {
    // x - D^-1 grad, D = diag(H): the test is scale-free (any positive scaling is exact).
    const Eigen::VectorXd trial = x - (qp.H * x + qp.g).cwiseQuotient(qp.H.diagonal());
    previous = state;
    for (Eigen::Index i = 0; i < n; ++i) state[i] = trial[i] < qp.lb[i] ? -1 : trial[i] > qp.ub[i] ? 1 : 0;
    if (state == previous) return true;
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (state[i] == 0) free.push_back(i), x[i] = 0.0;
      else x[i] = state[i] < 0 ? qp.lb[i] : qp.ub[i];
    }
    if (free.empty()) continue;
    // With x_F = 0, -(g + H x) is -(g_F + H_FA x_A) on F: the free block's right side.
    auto xf = solve_free_block(qp.H, free, -(qp.g + qp.H * x));
    if (!xf) return xf.status();
    x(free) = *xf;
  }
  x = clamp(x, qp);
  return false;
}

/// The active-set phase, then (if it cycled) projected Newton with an Armijo search along
/// the projection arc x(a) = clamp(x + a d) (the step taken, not the direction, measures
/// the decrease: Bertsekas 1982, Eq. 31), which converges from any start.
Result<BoxQpSolution> projected_newton(const BoxQp& qp, Eigen::VectorXd x, const BoxQpOptions& options) {
  BoxQpSolution sol;
  sol.x = clamp(x, qp);
  auto exact = primal_dual_active_set(qp, sol.x, options.active_set_iterations, sol.iterations);
  if (!exact) return exact.status();
  if (*exact) return sol;
  constexpr double kArmijo = 1e-4;
  for (int k = 0; k < options.max_iterations; ++k, ++sol.iterations) {
    const Eigen::VectorXd grad = qp.H * sol.x + qp.g;
    const double residual = (sol.x - clamp(sol.x - grad, qp)).lpNorm<Eigen::Infinity>();
    if (residual <= options.tolerance) break;
    auto dir = newton_direction(qp, sol.x, grad, std::min(1e-3, residual));
    if (!dir) return dir.status();
    const double f0 = box_qp_objective(qp, sol.x);
    double step = 1.0;
    Eigen::VectorXd trial = clamp(sol.x + *dir, qp);
    while (box_qp_objective(qp, trial) > f0 + kArmijo * grad.dot(trial - sol.x) && step > 1e-12) {
      step *= 0.5;
      trial = clamp(sol.x + step * *dir, qp);
    }
    if ((trial - sol.x).lpNorm<Eigen::Infinity>() == 0.0) break;  // no progress left in floating point
    sol.x = trial;
  }
  return sol;
}

}  // namespace

Result<BoxQpSolution> solve_box_qp(const BoxQp& qp, const Eigen::VectorXd& x0, const BoxQpOptions& options) {
  MCDT_RETURN_IF_ERROR(validate_box_qp(qp));
  const Eigen::Index n = qp.g.size();
  if (x0.size() != 0 && x0.size() != n)
    return InvalidArgument("start has " + std::to_string(x0.size()) + " entries, expected " + std::to_string(n));
  const Eigen::VectorXd start = x0.size() == n && x0.allFinite() ? x0 : Eigen::VectorXd::Zero(n);
  Result<BoxQpSolution> sol = OkStatus();
  if (qp.soft.C.rows() == 0 || qp.soft.weight == 0.0) {
    BoxQp pure = qp;
    pure.soft = {};
    sol = projected_newton(pure, start, options);
  } else {
    // Start the slacks at their best values for the start: the projection of C x.
    const Eigen::VectorXd x = clamp(start, qp);
    Eigen::VectorXd lifted_start(n + qp.soft.C.rows());
    lifted_start << x, (qp.soft.C * x).cwiseMax(qp.soft.lower).cwiseMin(qp.soft.upper);
    sol = projected_newton(lift_soft_rows(qp), lifted_start, options);
    if (sol) sol->x = Eigen::VectorXd(sol->x.head(n));
  }
  if (!sol) return sol.status();
  sol->kkt_residual = box_qp_kkt_residual(qp, sol->x);
  sol->objective = box_qp_objective(qp, sol->x);
  sol->converged = sol->kkt_residual <= options.tolerance;
  return sol;
}

}  // namespace mcdt::control
