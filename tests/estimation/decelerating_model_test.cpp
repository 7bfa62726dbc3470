// The exponentially decelerating model: F, Q against their definitions, the
// continuous-time process they come from, and coming to rest.

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "mcdt/estimation/decelerating_model.hpp"

namespace mcdt::estimation {
namespace {

TEST(DeceleratingModel, TransitionIsThePapersModel) {
  const ExponentialDecelerationModel m;  // T_v = 3 s
  EXPECT_NEAR(m.alpha(), std::pow(0.1, 1.0 / 3.0), 1e-15);
  for (double dt : {0.0, 1e-6, 0.025, 0.25, 1.0, 3.0, 10.0}) {
    const Matrix6d F = m.transition(dt);
    const double a = std::pow(m.alpha(), dt);
    const double b = dt == 0 ? 0.0 : (a - 1) / std::log(m.alpha());
    EXPECT_NEAR(F(3, 3), a, 1e-15);
    EXPECT_NEAR(F(0, 3), b, 1e-14 * (1 + b));
    EXPECT_NEAR(F(1, 4), b, 1e-14 * (1 + b));
    EXPECT_DOUBLE_EQ(F(0, 0), 1.0);
    EXPECT_DOUBLE_EQ(F(0, 4), 0.0);
  }
  EXPECT_NEAR(m.transition(3.0)(3, 3), 0.1, 1e-15);  // 10 % after T_v
}

/// Q(dt) by quadrature of int_0^dt Phi(u) G q G^T Phi(u)^T du, one axis.
Eigen::Matrix2d q_by_quadrature(double lambda, double q, double dt) {
  const int n = 20000;
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n; ++i) {
    const double u = (i + 0.5) * dt / n;
    const double e = std::exp(-lambda * u);
    const Eigen::Vector2d g(lambda > 0 ? (1 - e) / lambda : u, e);
    Q += g * g.transpose() * q * dt / n;
  }
  return Q;
}

TEST(DeceleratingModel, ProcessNoiseIsTheIntegratedVelocityNoise) {
  for (double Tv : {3.0, 0.5, 50.0, double(INFINITY)}) {
    DeceleratingModelParams p;
    p.velocity_decay_time = Tv;
    const ExponentialDecelerationModel m(p);
    for (double dt : {1e-4, 0.01, 0.1, 0.25, 0.3, 1.0, 5.0}) {
      const Matrix6d Q = m.process_noise(dt);
      const Eigen::Matrix2d Qx = q_by_quadrature(m.lambda(), 0.5, dt);
      EXPECT_NEAR(Q(0, 0), Qx(0, 0), 1e-6 * Qx(0, 0) + 1e-300) << Tv << " " << dt;
      EXPECT_NEAR(Q(0, 3), Qx(0, 1), 1e-6 * Qx(0, 1));
      EXPECT_NEAR(Q(3, 3), Qx(1, 1), 1e-6 * Qx(1, 1));
      EXPECT_NEAR(Q(5, 5) / Q(3, 3), 0.1 / 0.5, 1e-12);  // z axis: q = 0.1
      EXPECT_DOUBLE_EQ(Q(0, 1), 0.0);
      // Semigroup: one step of dt equals two of dt/2.
      const Matrix6d F2 = m.transition(dt / 2), Q2 = m.process_noise(dt / 2);
      EXPECT_LT((m.transition(dt) - F2 * F2).norm(), 1e-13);
      EXPECT_LT((Q - (F2 * Q2 * F2.transpose() + Q2)).norm(), 1e-12 * Q.norm());
    }
  }
  // Series and closed form agree across their switch (x = lambda dt = 0.1).
  const ExponentialDecelerationModel m;
  const double dt0 = 0.1 / m.lambda();
  const Matrix6d a = m.process_noise(dt0 * (1 - 1e-9)), b = m.process_noise(dt0 * (1 + 1e-9));
  EXPECT_LT((a - b).norm(), 1e-8 * a.norm());
}

TEST(DeceleratingModel, MatchesMonteCarloOfTheContinuousProcess) {
  // Euler-Maruyama on dv = -lambda v dt + dW, dp = v dt: fine steps, 20000 paths.
  const ExponentialDecelerationModel m;
  const double dt = 0.5, q = 0.5;
  const int steps = 500, paths = 20000;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n01;
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  const double h = dt / steps;
  for (int k = 0; k < paths; ++k) {
    double p = 0, v = 0;
    for (int i = 0; i < steps; ++i) {
      const double dw = std::sqrt(q * h) * n01(rng);
      p += v * h + 0.5 * dw * h;  // trapezoid for the position increment
      v += -m.lambda() * v * h + dw;
    }
    C += Eigen::Vector2d(p, v) * Eigen::Vector2d(p, v).transpose();
  }
  C /= paths;
  const Matrix6d Q = m.process_noise(dt);
  EXPECT_NEAR(C(0, 0) / Q(0, 0), 1.0, 0.04);
  EXPECT_NEAR(C(0, 1) / Q(0, 3), 1.0, 0.04);
  EXPECT_NEAR(C(1, 1) / Q(3, 3), 1.0, 0.04);
}

TEST(DeceleratingModel, ComesToRestWhileCovarianceGrows) {
  const ExponentialDecelerationModel m;
  PersonState s = m.initial_state({1, 2, 0.8}, 0.0);
  s.mean.tail<3>() << 1.0, 0.5, 0.2;
  const Eigen::Vector3d rest = s.mean.head<3>() + s.mean.tail<3>() / m.lambda();
  double prev_trace = s.covariance.topLeftCorner<3, 3>().trace();
  for (int k = 1; k <= 240; ++k) {
    ASSERT_TRUE(m.predict(s, 0.25 * k).ok());
    const double tr = s.covariance.topLeftCorner<3, 3>().trace();
    EXPECT_GT(tr, prev_trace);
    prev_trace = tr;
  }
  EXPECT_LT(s.mean.tail<3>().norm(), 1e-8);
  EXPECT_LT((s.mean.head<3>() - rest).norm(), 1e-8);
  // Velocity variance settles at q / (2 lambda).
  EXPECT_NEAR(s.covariance(3, 3), 0.5 / (2 * m.lambda()), 1e-6);
  EXPECT_NEAR(s.covariance(5, 5), 0.1 / (2 * m.lambda()), 1e-6);
  // The block-structured predict equals F P F^T + Q.
  PersonState a = m.initial_state({0, 0, 0}, 0), b = a;
  a.mean.tail<3>() << 0.3, 0.1, 0;
  b.mean = a.mean;
  ASSERT_TRUE(m.predict(a, 0.7).ok());
  const Matrix6d F = m.transition(0.7);
  EXPECT_LT((a.mean - F * b.mean).norm(), 1e-14);
  EXPECT_LT((a.covariance - (F * b.covariance * F.transpose() + m.process_noise(0.7))).norm(), 1e-12);
}

TEST(DeceleratingModel, RejectsBadParametersAndBackwardsTime) {
  DeceleratingModelParams p;
  p.velocity_decay_time = 0;
  EXPECT_FALSE(ExponentialDecelerationModel::create(p).ok());
  p = {};
  p.velocity_noise.x() = -1;
  EXPECT_FALSE(ExponentialDecelerationModel::create(p).ok());
  p = {};
  p.initial_variance[0] = NAN;
  EXPECT_FALSE(ExponentialDecelerationModel::create(p).ok());
  const ExponentialDecelerationModel m;
  PersonState s = m.initial_state({0, 0, 0}, 5.0);
  EXPECT_EQ(m.predict(s, 4.0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(m.predict(s, NAN).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.covariance.diagonal(), (Vector6d() << 100, 100, 10, 1, 1, 0.5).finished());
}

}  // namespace
}  // namespace mcdt::estimation
