// Kalman predict/update (Joseph form), gating, chi-square quantiles and bands.

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "mcdt/estimation/chi_square.hpp"
#include "mcdt/estimation/covariance.hpp"
#include "mcdt/estimation/kalman.hpp"

namespace mcdt::estimation {
namespace {

PersonState some_state() {
  PersonState s;
  s.mean << 1, 2, 0.8, 0.3, -0.2, 0;
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random();
  s.covariance = A * A.transpose() + Matrix6d::Identity();
  s.time = 1.0;
  return s;
}

TEST(Kalman, PositionUpdateEqualsGenericJosephUpdate) {
  PersonState a = some_state(), b = a;
  const PersonState c = a;
  const Eigen::Vector3d z(1.5, 1.7, 0.9);
  Eigen::Matrix3d R;
  R << 0.5, 0.1, 0, 0.1, 0.3, 0.05, 0, 0.05, 0.2;
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>().setIdentity();
  auto ra = update_position(a, z, R);
  auto rb = kalman_update<6, 3>(b, z, R, H);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_LT((a.mean - b.mean).norm(), 1e-12);
  EXPECT_LT((a.covariance - b.covariance).norm(), 1e-12);
  EXPECT_NEAR(ra->nis, rb->nis, 1e-12);
  // For the optimal gain Joseph equals the short form (I - K H) P.
  const Eigen::Matrix3d S = c.covariance.topLeftCorner<3, 3>() + R;
  const Eigen::Matrix<double, 6, 3> K = c.covariance.leftCols<3>() * S.inverse();
  const Matrix6d Pshort = (Matrix6d::Identity() - K * H) * c.covariance;
  EXPECT_LT((a.covariance - Pshort).norm(), 1e-10);
  EXPECT_LT((a.covariance - a.covariance.transpose()).norm(), 1e-15);
}

TEST(Kalman, DynamicSizeMatchesFixedSize) {
  PersonState a = some_state();
  GaussianStateX d;
  d.mean = a.mean;
  d.covariance = a.covariance;
  const Eigen::Vector3d z(0.2, 0.4, 0.1);
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 0.3;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, 6);
  H.leftCols(3).setIdentity();
  ASSERT_TRUE(update_position(a, z, R).ok());
  auto r = kalman_update<Eigen::Dynamic, Eigen::Dynamic>(d, Eigen::VectorXd(z), Eigen::MatrixXd(R), H);
  ASSERT_TRUE(r.ok());
  EXPECT_LT((a.mean - d.mean).norm(), 1e-12);
  EXPECT_LT((a.covariance - d.covariance).norm(), 1e-12);
  // predict
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(6, 6);
  F.topRightCorner(3, 3).setIdentity();
  kalman_predict<Eigen::Dynamic>(d, F, Eigen::MatrixXd::Identity(6, 6) * 0.01, 2.0);
  EXPECT_DOUBLE_EQ(d.time, 2.0);
}

TEST(Kalman, GateRejectsOutliersAndLeavesStateUnchanged) {
  PersonState s = some_state();
  const PersonState before = s;
  auto gate = ChiSquareGate::make(3, 0.99);
  ASSERT_TRUE(gate.ok());
  EXPECT_NEAR(gate->threshold, 11.344866730144373, 1e-9);
  auto r = update_position(s, before.mean.head<3>() + Eigen::Vector3d(100, 0, 0),
                           Eigen::Matrix3d::Identity(), &*gate);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->accepted);
  EXPECT_GT(r->nis, gate->threshold);
  EXPECT_EQ(s.mean, before.mean);
  EXPECT_EQ(s.covariance, before.covariance);
  r = update_position(s, before.mean.head<3>() + Eigen::Vector3d(0.1, 0, 0), Eigen::Matrix3d::Identity(), &*gate);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->accepted);
  EXPECT_FALSE(ChiSquareGate::make(3, 1.5).ok());
  EXPECT_FALSE(ChiSquareGate::make(0, 0.9).ok());
}

TEST(Kalman, RejectsBadInput) {
  PersonState s = some_state();
  EXPECT_EQ(update_position(s, Eigen::Vector3d(NAN, 0, 0), Eigen::Matrix3d::Identity()).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(update_position(s, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * -100).status().code(),
            StatusCode::kInvalidArgument);
  Eigen::Matrix3d inf = Eigen::Matrix3d::Identity();
  inf(1, 1) = INFINITY;
  EXPECT_EQ(update_position(s, Eigen::Vector3d::Zero(), inf).status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(check_covariance(Eigen::Matrix3d::Zero(), "zero").ok());
  EXPECT_FALSE(check_positive_definite(Eigen::Matrix3d::Zero(), "zero").ok());
  Eigen::Matrix2d corr;
  corr << 1, 1.2, 1.2, 1;
  EXPECT_FALSE(check_covariance(corr, "corr > 1").ok());
}

TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(chi_square_quantile(0.95, 1), 3.841458820694124, 1e-9);
  EXPECT_NEAR(chi_square_quantile(0.95, 3), 7.814727903251178, 1e-9);
  EXPECT_NEAR(chi_square_quantile(0.99, 2), 9.210340371976184, 1e-9);
  EXPECT_NEAR(chi_square_quantile(0.025, 100), 74.2219, 1e-3);  // printed tables, 4 decimals
  EXPECT_NEAR(chi_square_quantile(0.975, 100), 129.5612, 1e-3);
  EXPECT_NEAR(chi_square_cdf(7.814727903251178, 3), 0.95, 1e-12);
  EXPECT_TRUE(std::isnan(chi_square_quantile(1.0, 3)));
  // Band for the average of N runs: Bar-Shalom's example, N = 50, n = 2 -> [1.5, 2.6].
  const ChiSquareBand b = average_chi_square_band(2, 50, 0.95);
  EXPECT_NEAR(b.lower, 1.5, 0.02);
  EXPECT_NEAR(b.upper, 2.6, 0.02);
  const ChiSquareBand b1 = average_chi_square_band(1, 100, 0.95);
  EXPECT_NEAR(b1.lower, 0.742219, 1e-5);
  EXPECT_NEAR(b1.upper, 1.295612, 1e-5);
}

}  // namespace
}  // namespace mcdt::estimation
