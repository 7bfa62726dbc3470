// Formation geometry: saturated repulsion, the spread target and bearing correction.

#include <cmath>

#include <gtest/gtest.h>

#include <mcdt/control/formation_geometry.hpp>

namespace {

using namespace mcdt::control;
constexpr double kDeg = M_PI / 180.0;

TEST(FormationGeometry, RepulsionGrowsInsideTheRadiusAndSaturates) {
  const RepulsionParams p{4.0, 1.0, 1.5};
  const Eigen::Vector3d self(0, 0, 8);
  EXPECT_EQ(teammate_repulsion(self, {{5, 0, 8}}, p), Eigen::Vector3d::Zero());  // outside
  const Eigen::Vector3d one = teammate_repulsion(self, {{3, 0, 8}}, p);
  EXPECT_NEAR(one.x(), -1.0, 1e-12);  // 1 m intrusion, pushed west
  const Eigen::Vector3d two = teammate_repulsion(self, {{1, 0, 8}, {0, 1, 8}}, p);
  EXPECT_NEAR(two.norm(), 1.5, 1e-12);  // 3 + 3 m/s summed, saturated
  EXPECT_NEAR(two.x(), two.y(), 1e-12);
  EXPECT_EQ(teammate_repulsion(self, {self, {NAN, 0, 0}}, p), Eigen::Vector3d::Zero());
}

TEST(FormationGeometry, TargetSeparationIsEvenSpacingCapped) {
  EXPECT_NEAR(spread_target_separation(2, 0.0, 90 * kDeg), 90 * kDeg, 1e-12);   // 180 capped
  EXPECT_NEAR(spread_target_separation(5, 0.0, 90 * kDeg), 72 * kDeg, 1e-12);   // 360 / 5
  EXPECT_NEAR(spread_target_separation(2, 60 * kDeg, 90 * kDeg), 60 * kDeg, 1e-12);
  EXPECT_NEAR(spread_target_separation(1, 0.0, 90 * kDeg), 90 * kDeg, 1e-12);
}

TEST(FormationGeometry, BearingCorrectionSplitsTheGapAndBreaksTies) {
  // 30 deg apart, target 90: each turns 30 deg away from the other.
  EXPECT_NEAR(spread_bearing_correction(30 * kDeg, {0.0}, 90 * kDeg, true), 30 * kDeg, 1e-12);
  EXPECT_NEAR(spread_bearing_correction(0.0, {30 * kDeg}, 90 * kDeg, false), -30 * kDeg, 1e-12);
  // Across the +-180 wrap: 170 and -170 deg are 20 deg apart.
  EXPECT_NEAR(spread_bearing_correction(170 * kDeg, {-170 * kDeg}, 90 * kDeg, true), -35 * kDeg, 1e-12);
  EXPECT_EQ(spread_bearing_correction(0.0, {100 * kDeg}, 90 * kDeg, true), 0.0);  // far enough
  // Same bearing: the tie-break sends the two robots opposite ways.
  EXPECT_GT(spread_bearing_correction(1.0, {1.0}, 90 * kDeg, true), 0.0);
  EXPECT_LT(spread_bearing_correction(1.0, {1.0}, 90 * kDeg, false), 0.0);
  // Sandwiched evenly: no net turn.
  EXPECT_NEAR(spread_bearing_correction(0.0, {-60 * kDeg, 60 * kDeg}, 90 * kDeg, true), 0.0, 1e-12);
}

}  // namespace
