// The box-constrained QP solver against the KKT conditions on random problems (active
// bounds, infinite bounds, fixed variables, infeasible starts, soft rows), and its refusals.

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <mcdt/control/box_qp.hpp>

namespace {

using mcdt::control::BoxQp;
using mcdt::control::solve_box_qp;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kKktTol = 1e-6;

/// A random SPD problem of size n; about a third of the bounds cut the unconstrained
/// minimiser (active at the solution), some are infinite, some variables are fixed.
BoxQp random_problem(std::mt19937_64& rng, int n, bool with_soft) {
  std::normal_distribution<double> z(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BoxQp qp;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = z(rng);
  qp.H = a * a.transpose() + 0.05 * Eigen::MatrixXd::Identity(n, n);
  qp.g.resize(n);
  qp.lb.resize(n);
  qp.ub.resize(n);
  for (int i = 0; i < n; ++i) {
    qp.g[i] = 5.0 * z(rng);
    const double centre = z(rng), half = 0.1 + u(rng);
    qp.lb[i] = u(rng) < 0.15 ? -kInf : centre - half;
    qp.ub[i] = u(rng) < 0.15 ? kInf : centre + half;
    if (u(rng) < 0.05) qp.lb[i] = qp.ub[i] = centre;  // a fixed variable
  }
  if (with_soft) {
    const int m = 1 + static_cast<int>(u(rng) * 2 * n);
    qp.soft.C.resize(m, n);
    qp.soft.lower.resize(m);
    qp.soft.upper.resize(m);
    for (int r = 0; r < m; ++r) {
      for (int j = 0; j < n; ++j) qp.soft.C(r, j) = z(rng);
      qp.soft.lower[r] = u(rng) < 0.3 ? -kInf : -0.5 * u(rng);
      qp.soft.upper[r] = u(rng) < 0.3 ? kInf : 0.5 * u(rng);
    }
    qp.soft.weight = std::pow(10.0, 3.0 * u(rng));  // 1 .. 1000
  }
  return qp;
}

/// The KKT conditions of the box problem, entry by entry: x within its bounds; the
/// gradient (= the bound multipliers) vanishes on free entries, is >= 0 at a lower bound
/// and <= 0 at an upper bound. Returns the number of active bounds.
int expect_kkt(const BoxQp& qp, const Eigen::VectorXd& x, int seed) {
  const Eigen::VectorXd grad = mcdt::control::box_qp_gradient(qp, x);
  int active = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    EXPECT_GE(x[i], qp.lb[i]) << "seed " << seed << " entry " << i;
    EXPECT_LE(x[i], qp.ub[i]) << "seed " << seed << " entry " << i;
    const bool at_lb = x[i] - qp.lb[i] <= kKktTol, at_ub = qp.ub[i] - x[i] <= kKktTol;
    if (at_lb && at_ub) continue;  // fixed: any multiplier
    if (at_lb) {
      EXPECT_GE(grad[i], -kKktTol) << "seed " << seed << " entry " << i;
      ++active;
    } else if (at_ub) {
      EXPECT_LE(grad[i], kKktTol) << "seed " << seed << " entry " << i;
      ++active;
    } else {
      EXPECT_NEAR(grad[i], 0.0, kKktTol) << "seed " << seed << " entry " << i;
    }
  }
  return active;
}

TEST(BoxQp, SatisfiesKktOnRandomProblemsFromInfeasibleStarts) {
  int active = 0, solved = 0;
  for (int seed = 0; seed < 300; ++seed) {
    std::mt19937_64 rng(seed);
    const int n = 2 + seed % 30;
    const BoxQp qp = random_problem(rng, n, false);
    // Start far outside the box: the solver must project it first.
    const Eigen::VectorXd start = Eigen::VectorXd::Constant(n, seed % 2 ? 1e3 : -1e3);
    // Every third problem by projected Newton alone (no active-set phase): both paths.
    mcdt::control::BoxQpOptions options;
    if (seed % 3 == 0) options.active_set_iterations = 0;
    auto sol = solve_box_qp(qp, start, options);
    ASSERT_TRUE(sol.ok()) << "seed " << seed << ": " << sol.status().to_string();
    EXPECT_TRUE(sol->converged) << "seed " << seed << " residual " << sol->kkt_residual;
    EXPECT_LE(sol->kkt_residual, kKktTol) << "seed " << seed;
    active += expect_kkt(qp, sol->x, seed);
    ++solved;
  }
  EXPECT_EQ(solved, 300);
  EXPECT_GT(active, 300);  // the sweep exercises active bounds, not only interior optima
}

TEST(BoxQp, SoftRowsMinimiseThePenalisedObjective) {
  for (int seed = 0; seed < 200; ++seed) {
    std::mt19937_64 rng(1000 + seed);
    const int n = 2 + seed % 20;
    const BoxQp qp = random_problem(rng, n, true);
    mcdt::control::BoxQpOptions options;
    if (seed % 3 == 0) options.active_set_iterations = 0;
    auto sol = solve_box_qp(qp, Eigen::VectorXd::Constant(n, 50.0), options);
    ASSERT_TRUE(sol.ok()) << "seed " << seed << ": " << sol.status().to_string();
    EXPECT_LE(sol->kkt_residual, kKktTol) << "seed " << seed;
    expect_kkt(qp, sol->x, seed);
    // Independent of the gradient code: no random point of the box does better.
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 50; ++k) {
      Eigen::VectorXd y = sol->x;
      for (int i = 0; i < n; ++i) {
        const double lo = std::max(qp.lb[i], y[i] - 1.0), hi = std::min(qp.ub[i], y[i] + 1.0);
        y[i] = lo + (hi - lo) * u(rng);
      }
      EXPECT_GE(mcdt::control::box_qp_objective(qp, y), sol->objective - 1e-9) << "seed " << seed;
    }
  }
}

TEST(BoxQp, UnboundedProblemGivesTheNewtonPoint) {
  std::mt19937_64 rng(7);
  BoxQp qp = random_problem(rng, 12, false);
  qp.lb.setConstant(-kInf);
  qp.ub.setConstant(kInf);
  auto sol = solve_box_qp(qp);
  ASSERT_TRUE(sol.ok());
  const Eigen::VectorXd expected = qp.H.llt().solve(-qp.g);
  EXPECT_LE((sol->x - expected).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LE(sol->iterations, 2);
}

TEST(BoxQp, RefusesInfeasibleBoundsNamingTheEntry) {
  std::mt19937_64 rng(3);
  BoxQp qp = random_problem(rng, 5, false);
  qp.lb[2] = 2.0;
  qp.ub[2] = 1.0;
  auto sol = solve_box_qp(qp);
  ASSERT_FALSE(sol.ok());
  EXPECT_EQ(sol.status().code(), mcdt::StatusCode::kInvalidArgument);
  EXPECT_NE(sol.status().message().find("infeasible bounds: lb[2]"), std::string::npos) << sol.status().message();
}

TEST(BoxQp, RefusesBadProblemsWithClearErrors) {
  std::mt19937_64 rng(4);
  const BoxQp good = random_problem(rng, 4, true);
  auto message = [](const BoxQp& qp) { return solve_box_qp(qp).status().message(); };
  BoxQp nan_g = good;
  nan_g.g[1] = NAN;
  EXPECT_NE(message(nan_g).find("g[1] is not finite"), std::string::npos);
  BoxQp not_spd = good;
  not_spd.H = -Eigen::MatrixXd::Identity(4, 4);
  not_spd.lb.setConstant(-1.0);  // negative definite: the reduced Newton system fails
  not_spd.ub.setConstant(1.0);
  not_spd.g.setConstant(1e-3);
  EXPECT_NE(message(not_spd).find("not positive definite"), std::string::npos);
  BoxQp asym = good;
  asym.H(0, 1) += 1.0;
  EXPECT_NE(message(asym).find("not symmetric"), std::string::npos);
  BoxQp sizes = good;
  sizes.ub.resize(3);
  EXPECT_NE(message(sizes).find("ub has 3 entries, expected 4"), std::string::npos);
  BoxQp soft = good;
  soft.soft.lower[0] = 1.0;
  soft.soft.upper[0] = 0.0;
  EXPECT_NE(message(soft).find("infeasible bounds: soft.lower[0]"), std::string::npos);
  EXPECT_FALSE(solve_box_qp(good, Eigen::VectorXd::Zero(7)).ok());  // start of the wrong size
}

}  // namespace
