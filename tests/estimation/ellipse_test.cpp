#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <mcdt/estimation/ellipse.hpp>

using mcdt::estimation::covariance_ellipse;

TEST(CovarianceEllipse, AxesAndAngleOfARotatedDiagonal) {
  // sd 2 along 30 deg, sd 1 across: k = 3 gives semi-axes 6 and 3.
  const double angle = M_PI / 6;
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(angle).toRotationMatrix();
  const Eigen::Matrix2d C = R * Eigen::Vector2d(4.0, 1.0).asDiagonal() * R.transpose();
  auto e = covariance_ellipse({1.0, -2.0}, C, 3.0);
  ASSERT_TRUE(e.ok()) << e.status().message();
  EXPECT_NEAR(e->semi_major, 6.0, 1e-12);
  EXPECT_NEAR(e->semi_minor, 3.0, 1e-12);
  EXPECT_NEAR(e->angle_rad, angle, 1e-12);
  EXPECT_EQ(e->center, Eigen::Vector2d(1.0, -2.0));
}

TEST(CovarianceEllipse, AngleStaysInTheHalfOpenRange) {
  // Major axis at -60 deg and at 90 deg (the same line as -90).
  for (double a : {-M_PI / 3, M_PI / 2}) {
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(a).toRotationMatrix();
    auto e = covariance_ellipse({0, 0}, R * Eigen::Vector2d(9.0, 1.0).asDiagonal() * R.transpose(), 1.0);
    ASSERT_TRUE(e.ok());
    EXPECT_GT(e->angle_rad, -M_PI / 2);
    EXPECT_LE(e->angle_rad, M_PI / 2);
    EXPECT_NEAR(std::cos(2 * e->angle_rad), std::cos(2 * a), 1e-12);
  }
}

TEST(CovarianceEllipse, ZeroCovarianceIsAPoint) {
  auto e = covariance_ellipse({3, 4}, Eigen::Matrix2d::Zero(), 3.0);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->semi_major, 0.0);
  EXPECT_EQ(e->semi_minor, 0.0);
}

TEST(CovarianceEllipse, RejectsBadInput) {
  Eigen::Matrix2d not_psd;
  not_psd << 1, 2, 2, 1;  // eigenvalues 3 and -1
  EXPECT_FALSE(covariance_ellipse({0, 0}, not_psd, 3.0).ok());
  EXPECT_FALSE(covariance_ellipse({0, NAN}, Eigen::Matrix2d::Identity(), 3.0).ok());
  EXPECT_FALSE(covariance_ellipse({0, 0}, Eigen::Matrix2d::Identity(), 0.0).ok());
  auto e = covariance_ellipse({0, 0}, not_psd, 3.0);
  EXPECT_NE(e.status().message().find("ellipse covariance"), std::string::npos) << e.status().message();
}
