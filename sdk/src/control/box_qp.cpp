#include "mcdt/control/box_qp.hpp"

#include <algorithm>
#include <cmath>
#include <string>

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

/// The generalized Hessian at x: H plus w c_i c_i' for the soft rows outside their interval.
Eigen::MatrixXd generalized_hessian(const BoxQp& qp, const Eigen::VectorXd& violation) {
  Eigen::MatrixXd hess = qp.H;
  for (Eigen::Index i = 0; i < violation.size(); ++i)
    if (violation[i] != 0.0) hess.noalias() += qp.soft.weight * qp.soft.C.row(i).transpose() * qp.soft.C.row(i);
  return hess;
}

/// Projected Newton direction: Newton on the free components, scaled gradient on the
/// components held at a bound that the gradient pushes outward (the binding set).
Result<Eigen::VectorXd> newton_direction(const BoxQp& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& grad,
                                         double eps) {
  const Eigen::Index n = x.size();
  Eigen::VectorXi free_idx(n);
  Eigen::Index nf = 0;
  Eigen::VectorXd dir = Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd hess = generalized_hessian(qp, soft_violation(qp.soft, x));
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool binding = (x[i] <= qp.lb[i] + eps && grad[i] > 0) || (x[i] >= qp.ub[i] - eps && grad[i] < 0);
    if (binding)
      dir[i] = -grad[i] / hess(i, i);
    else
      free_idx[nf++] = i;
  }
  if (nf == 0) return dir;
  Eigen::MatrixXd hf(nf, nf);
  Eigen::VectorXd gf(nf);
  for (Eigen::Index a = 0; a < nf; ++a) {
    gf[a] = grad[free_idx[a]];
    for (Eigen::Index b = 0; b < nf; ++b) hf(a, b) = hess(free_idx[a], free_idx[b]);
  }
  Eigen::LLT<Eigen::MatrixXd> llt(hf);
  if (llt.info() != Eigen::Success) return InvalidArgument("H is not positive definite");
  const Eigen::VectorXd df = llt.solve(-gf);
  for (Eigen::Index a = 0; a < nf; ++a) dir[free_idx[a]] = df[a];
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

Result<BoxQpSolution> solve_box_qp(const BoxQp& qp, const Eigen::VectorXd& x0, const BoxQpOptions& options) {
  MCDT_RETURN_IF_ERROR(validate_box_qp(qp));
  const Eigen::Index n = qp.g.size();
  if (x0.size() != 0 && x0.size() != n)
    return InvalidArgument("start has " + std::to_string(x0.size()) + " entries, expected " + std::to_string(n));
  BoxQpSolution sol;
  sol.x = clamp(x0.size() == n && x0.allFinite() ? x0 : Eigen::VectorXd::Zero(n), qp);
  constexpr double kArmijo = 1e-4;
  for (sol.iterations = 0; sol.iterations < options.max_iterations; ++sol.iterations) {
    const Eigen::VectorXd grad = box_qp_gradient(qp, sol.x);
    sol.kkt_residual = (sol.x - clamp(sol.x - grad, qp)).lpNorm<Eigen::Infinity>();
    if (sol.kkt_residual <= options.tolerance) break;
    auto dir = newton_direction(qp, sol.x, grad, std::min(1e-3, sol.kkt_residual));
    if (!dir) return dir.status();
    // Armijo along the projection arc x(a) = clamp(x + a d): the step taken, not the
    // direction, measures the decrease (Bertsekas 1982, Eq. 31 in this simple form).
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
  sol.kkt_residual = box_qp_kkt_residual(qp, sol.x);
  sol.objective = box_qp_objective(qp, sol.x);
  sol.converged = sol.kkt_residual <= options.tolerance;
  return sol;
}

}  // namespace mcdt::control
