// One axis of the condensed double-integrator MPC: the plan obeys the model and the
// bounds, reaches a far goal at the acceleration and velocity limits, tracks a moving
// reference, and refuses bad parameters and inputs.

#include <cmath>

#include <gtest/gtest.h>

#include <mcdt/control/double_integrator_mpc.hpp>

namespace {

using mcdt::control::AxisLimits;
using mcdt::control::AxisState;
using mcdt::control::DoubleIntegratorMpc;

DoubleIntegratorMpc make_mpc() {
  auto mpc = DoubleIntegratorMpc::create({});
  EXPECT_TRUE(mpc.ok()) << mpc.status().to_string();
  return std::move(*mpc);
}

TEST(DoubleIntegratorMpc, PlanFollowsTheModelAndTheBounds) {
  const auto mpc = make_mpc();
  const int n = mpc.params().steps;
  const double dt = mpc.params().dt;
  for (int seed = 0; seed < 50; ++seed) {
    const AxisState s{0.3 * seed - 7.0, std::sin(seed) * 4.0};  // some start faster than the limit
    const Eigen::VectorXd r = Eigen::VectorXd::Constant(n, std::cos(seed) * 12.0);
    auto plan = mpc.plan(s, r, Eigen::VectorXd::Zero(n), AxisLimits{5.0, 3.0});
    ASSERT_TRUE(plan.ok()) << plan.status().to_string();
    double p = s.position, v = s.velocity;
    for (int k = 0; k < n; ++k) {
      EXPECT_LE(std::abs(plan->acceleration[k]), 5.0 + 1e-12) << "seed " << seed;
      p += dt * v + 0.5 * dt * dt * plan->acceleration[k];
      v += dt * plan->acceleration[k];
      EXPECT_NEAR(plan->position[k], p, 1e-9);
      EXPECT_NEAR(plan->velocity[k], v, 1e-9);
    }
    // Soft limit: once the bound can have been reached (|v0| - 3 over 5 m/s^2), the
    // velocity stays within it up to the penalty's slack: a tenth of a m/s at the default
    // weight 1000, a thousandth at 1e6 (the slack shrinks as 1/weight).
    const int reachable = static_cast<int>(std::ceil(std::max(0.0, std::abs(s.velocity) - 3.0) / (5.0 * dt)));
    auto stiff_params = mpc.params();
    stiff_params.velocity_limit_weight = 1e6;
    auto stiff = DoubleIntegratorMpc::create(stiff_params)->plan(s, r, Eigen::VectorXd::Zero(n), AxisLimits{5.0, 3.0});
    ASSERT_TRUE(stiff.ok());
    for (int k = reachable; k < n; ++k) {
      EXPECT_LE(std::abs(plan->velocity[k]), 3.1) << "seed " << seed << " k " << k;
      EXPECT_LE(std::abs(stiff->velocity[k]), 3.001) << "seed " << seed << " k " << k;
    }
  }
}

TEST(DoubleIntegratorMpc, FarGoalSaturatesAccelerationThenCruisesAtTheLimit) {
  const auto mpc = make_mpc();
  const int n = mpc.params().steps;
  auto plan = mpc.plan({0.0, 0.0}, Eigen::VectorXd::Constant(n, 50.0), Eigen::VectorXd::Zero(n), {5.0, 3.0});
  ASSERT_TRUE(plan.ok());
  EXPECT_NEAR(plan->acceleration[0], 5.0, 1e-9);  // the bound is active
  EXPECT_NEAR(plan->velocity[n - 1], 3.0, 0.05);  // cruising at the (soft) velocity limit
}

TEST(DoubleIntegratorMpc, TracksAMovingReferenceWithoutLag) {
  const auto mpc = make_mpc();
  const int n = mpc.params().steps;
  const double dt = mpc.params().dt;
  // Already on a reference moving at 1.6 m/s: the plan keeps that speed.
  Eigen::VectorXd r(n);
  for (int k = 0; k < n; ++k) r[k] = 1.6 * dt * (k + 1);
  auto plan = mpc.plan({0.0, 1.6}, r, Eigen::VectorXd::Constant(n, 1.6), {5.0, 3.0});
  ASSERT_TRUE(plan.ok());
  EXPECT_LE(plan->acceleration.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(plan->velocity[0], 1.6, 1e-9);
}

TEST(DoubleIntegratorMpc, RefusesBadParametersAndInputs) {
  mcdt::control::DoubleIntegratorMpcParams p;
  p.dt = 0.0;
  EXPECT_NE(DoubleIntegratorMpc::create(p).status().message().find("dt must be > 0"), std::string::npos);
  p = {};
  p.steps = 0;
  EXPECT_NE(DoubleIntegratorMpc::create(p).status().message().find("steps must be in"), std::string::npos);
  p = {};
  p.acceleration_weight = 0.0;
  EXPECT_NE(DoubleIntegratorMpc::create(p).status().message().find("strictly convex"), std::string::npos);
  const auto mpc = make_mpc();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(16);
  EXPECT_NE(mpc.plan({NAN, 0.0}, zero, zero, {}).status().message().find("not finite"), std::string::npos);
  EXPECT_NE(mpc.plan({0.0, 0.0}, zero, zero, {-1.0, 3.0}).status().message().find("limits must be > 0"),
            std::string::npos);
  EXPECT_NE(mpc.plan({0.0, 0.0}, Eigen::VectorXd::Zero(3), zero, {}).status().message().find("need 16 steps"),
            std::string::npos);
}

}  // namespace
