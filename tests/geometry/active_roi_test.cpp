// Active ROI: the formula, min height, moving into the image, clipping, fall-backs.

#include <cmath>

#include <gtest/gtest.h>

#include "mcdt/geometry/active_roi.hpp"
#include "scenario.hpp"

namespace mcdt::testing {
namespace {

struct Fixture {
  CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  CameraMount mount = CameraMount::reference();
  PoseWithCovariance robot;
  Fixture() {
    robot.pose.position = {0, 0, 8};
    robot.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-5, 1e-5, 1e-5;
  }
};

TEST(ActiveRoi, FollowsPaperEquationsWithOutwardMargins) {
  Fixture f;
  const Eigen::Vector3d p(8, 0, 0.845);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 0.25;
  ActiveRoiOptions o;
  auto roi = compute_active_roi(f.K, f.robot, f.mount, p, P, o);
  ASSERT_TRUE(roi.ok()) << roi.status().to_string();
  ASSERT_EQ(roi->status, RoiStatus::kInside);
  const PersonImage& img = roi->person;
  const double top = img.head.mean.y() - 3 * img.head.sigma_v();
  const double bottom = img.feet.mean.y() + 3 * img.feet.sigma_v();
  EXPECT_NEAR(roi->rect.top(), top, 1e-9);
  EXPECT_NEAR(roi->rect.bottom(), bottom, 1e-9);
  EXPECT_NEAR(roi->rect.width, 4.0 / 3.0 * (bottom - top), 1e-9);
  EXPECT_NEAR(roi->rect.x + roi->rect.width / 2, img.center.mean.x(), 1e-9);
  EXPECT_GT(img.head.sigma_v(), 0);
}

TEST(ActiveRoi, MinimumHeightAndMovedInsideTheImage) {
  Fixture f;
  f.robot.covariance.setZero();
  // Far away on the optical axis, tiny covariance: the person is ~17 px tall, so the
  // 30 px floor applies.
  const RigidTransform T = camera_in_world(f.robot.pose, f.mount);
  const Eigen::Vector3d far_p = T.t + 150.0 * T.R.col(2);
  auto far = compute_active_roi(f.K, f.robot, f.mount, far_p, Eigen::Matrix3d::Identity() * 1e-8);
  ASSERT_TRUE(far.ok());
  EXPECT_EQ(far->status, RoiStatus::kInside);
  EXPECT_LT(far->person.feet.mean.y() - far->person.head.mean.y(), 30.0);
  EXPECT_NEAR(far->rect.height, 30.0, 1e-9);
  EXPECT_NEAR(far->rect.width, 40.0, 1e-9);
  // Near the left image border: moved right to fit, not shrunk.
  const CameraIntrinsics& K = f.K;
  auto ray = pixel_to_world_ray(K, f.robot.pose, f.mount, {5, 543});
  ASSERT_TRUE(ray.has_value());
  const Eigen::Vector3d C = camera_in_world(f.robot.pose, f.mount).t;
  const double s = (0.845 - C.z()) / ray->z();
  auto edge = compute_active_roi(K, f.robot, f.mount, C + s * (*ray), Eigen::Matrix3d::Identity() * 0.01);
  ASSERT_TRUE(edge.ok());
  EXPECT_EQ(edge->status, RoiStatus::kInside);
  EXPECT_DOUBLE_EQ(edge->rect.x, 0.0);
  EXPECT_NEAR(edge->rect.width, 4.0 / 3.0 * edge->rect.height, 1e-9);
}

TEST(ActiveRoi, HugeCovarianceIsClippedToTheImage) {
  Fixture f;
  auto roi = compute_active_roi(f.K, f.robot, f.mount, {8, 0, 0.845}, Eigen::Matrix3d::Identity() * 100);
  ASSERT_TRUE(roi.ok());
  EXPECT_EQ(roi->status, RoiStatus::kClipped);
  EXPECT_GE(roi->rect.x, 0);
  EXPECT_GE(roi->rect.y, 0);
  EXPECT_LE(roi->rect.right(), f.K.width);
  EXPECT_LE(roi->rect.bottom(), f.K.height);
}

TEST(ActiveRoi, BehindCameraAndOffImageFallBackToWholeImage) {
  Fixture f;
  auto behind = compute_active_roi(f.K, f.robot, f.mount, {-10, 0, 0.845}, Eigen::Matrix3d::Identity());
  ASSERT_TRUE(behind.ok());
  EXPECT_EQ(behind->status, RoiStatus::kBehindCamera);
  EXPECT_TRUE(behind->use_whole_image());
  EXPECT_DOUBLE_EQ(behind->rect.width, f.K.width);
  EXPECT_DOUBLE_EQ(behind->rect.height, f.K.height);
  // In front but far to the side: projects outside the image.
  auto off = compute_active_roi(f.K, f.robot, f.mount, {8, 30, 0.845}, Eigen::Matrix3d::Identity() * 0.01);
  ASSERT_TRUE(off.ok());
  EXPECT_EQ(off->status, RoiStatus::kOffImage) << to_string(off->status);
  EXPECT_TRUE(off->use_whole_image());
  EXPECT_DOUBLE_EQ(off->rect.width, f.K.width);
}

TEST(ActiveRoi, RejectsBadInput) {
  Fixture f;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_EQ(compute_active_roi(f.K, f.robot, f.mount, {NAN, 0, 0}, I).status().code(), StatusCode::kInvalidArgument);
  Eigen::Matrix3d bad = I;
  bad(1, 1) = -2;
  EXPECT_EQ(compute_active_roi(f.K, f.robot, f.mount, {8, 0, 0}, bad).status().code(), StatusCode::kInvalidArgument);
  ActiveRoiOptions o;
  o.aspect = 0;
  EXPECT_EQ(compute_active_roi(f.K, f.robot, f.mount, {8, 0, 0}, I, o).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mcdt::testing
