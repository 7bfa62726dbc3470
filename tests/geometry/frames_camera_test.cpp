// Frames, the camera model against OpenCV, Jacobians against finite differences,
// intrinsics validation.

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/geometry/frames.hpp"
#include "mcdt/geometry/pinhole.hpp"
#include "scenario.hpp"

namespace mcdt::testing {
namespace {

TEST(Frames, EulerConventionZyxFluEnu) {
  // yaw +90 deg: body forward (x) points north (world +y).
  Eigen::Vector3d x = rotation_from_rpy({0, 0, M_PI / 2}) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR((x - Eigen::Vector3d::UnitY()).norm(), 0, 1e-15);
  // pitch +30 deg turns the nose down.
  x = rotation_from_rpy({0, deg(30), 0}) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x.z(), -0.5, 1e-15);
  // roll +90 deg turns body left (y) up.
  Eigen::Vector3d y = rotation_from_rpy({M_PI / 2, 0, 0}) * Eigen::Vector3d::UnitY();
  EXPECT_NEAR((y - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
  // Z-Y-X composition.
  const Eigen::Vector3d rpy(0.1, -0.2, 2.5);
  const Eigen::Matrix3d R = rotation_from_rpy({0, 0, rpy[2]}) * rotation_from_rpy({0, rpy[1], 0}) *
                            rotation_from_rpy({rpy[0], 0, 0});
  EXPECT_NEAR((rotation_from_rpy(rpy) - R).norm(), 0, 1e-15);
  EXPECT_NEAR((rpy_from_rotation(R) - rpy).norm(), 0, 1e-14);
}

TEST(Frames, RotationVectorMatchesRodrigues) {
  const Eigen::Vector3d th(0.3, -0.2, 0.5);
  cv::Mat rv = (cv::Mat_<double>(3, 1) << th.x(), th.y(), th.z()), Rm;
  cv::Rodrigues(rv, Rm);
  const Eigen::Matrix3d R = rotation_from_vector(th);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(R(i, j), Rm.at<double>(i, j), 1e-14);
  EXPECT_NEAR((rotation_from_vector(Eigen::Vector3d(1e-9, 0, 0)) - Eigen::Matrix3d::Identity()).norm(), std::sqrt(2.0) * 1e-9, 1e-15);
}

TEST(Frames, ReferenceMountLooks45DegDownForward) {
  const CameraMount m = CameraMount::reference();
  ASSERT_TRUE(m.validate().ok());
  const Eigen::Vector3d axis = m.R_BC.col(2);  // optical z in the body
  EXPECT_NEAR(axis.x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(axis.z(), -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR((m.R_BC.col(0) - Eigen::Vector3d(0, -1, 0)).norm(), 0, 1e-15);  // image right = body right
  EXPECT_NEAR(m.R_BC.determinant(), 1.0, 1e-15);
  EXPECT_EQ(m.t_BC, Eigen::Vector3d(0.18, 0, -0.07));
  // In the world: robot at 8 m facing north, the camera centre is 0.18 m north, 7 cm lower.
  Pose pose{{0, 0, 8}, {0, 0, M_PI / 2}};
  const RigidTransform T = camera_in_world(pose, m);
  EXPECT_NEAR((T.t - Eigen::Vector3d(0, 0.18, 7.93)).norm(), 0, 1e-14);
}

TEST(Camera, ProjectionMatchesOpenCvProjectPoints) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (bool distorted : {false, true}) {
    const CameraIntrinsics K = test_camera(distorted);
    std::vector<cv::Point3d> obj;
    for (int i = 0; i < 2000; ++i) obj.emplace_back(0.75 * U(rng), 0.42 * U(rng), 1.0 + 0.0 * U(rng));
    std::vector<cv::Point2d> img;
    cv::Mat Km = (cv::Mat_<double>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
    cv::Mat D = (cv::Mat_<double>(1, 5) << K.k1, K.k2, K.p1, K.p2, K.k3);
    cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), Km, D, img);
    for (size_t i = 0; i < obj.size(); ++i) {
      const Eigen::Vector2d uv = project_camera_point(K, {obj[i].x, obj[i].y, obj[i].z});
      EXPECT_NEAR(uv.x(), img[i].x, 1e-9);
      EXPECT_NEAR(uv.y(), img[i].y, 1e-9);
    }
  }
}

TEST(Camera, UndistortionMatchesOpenCvRunToConvergence) {
  const CameraIntrinsics K = test_camera(true);
  std::vector<cv::Point2d> px;
  for (double u = -0.5; u <= K.width; u += K.width / 20.0)
    for (double v = -0.5; v <= K.height; v += K.height / 10.0) px.emplace_back(u, v);
  cv::Mat Km = (cv::Mat_<double>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  cv::Mat D = (cv::Mat_<double>(1, 5) << K.k1, K.k2, K.p1, K.p2, K.k3);
  std::vector<cv::Point2d> und;
  cv::undistortPoints(px, und, Km, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 500, 1e-16));
  for (size_t i = 0; i < px.size(); ++i) {
    auto r = pixel_to_camera_ray(K, {px[i].x, px[i].y});
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(r->x(), und[i].x, 1e-9);
    EXPECT_NEAR(r->y(), und[i].y, 1e-9);
    // And it is an exact inverse of the distortion.
    const Eigen::Vector2d back = project_camera_point(K, *r);
    EXPECT_NEAR((back - Eigen::Vector2d(px[i].x, px[i].y)).norm(), 0, 1e-9);
  }
}

TEST(Camera, ProjectionJacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const Scenario s = random_scenario(rng);
    ProjectionJacobians J;
    auto p = project_world_point(s.K, s.robot.pose, s.mount, s.P, &J);
    ASSERT_TRUE(p.ok());
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[i] = h;
      const Eigen::Vector2d fd = (project_world_point(s.K, s.robot.pose, s.mount, s.P + d)->pixel -
                                  project_world_point(s.K, s.robot.pose, s.mount, s.P - d)->pixel) / (2 * h);
      EXPECT_LT((fd - J.d_point.col(i)).norm(), 1e-5 * (1 + J.d_point.col(i).norm()));
    }
    for (int i = 0; i < 6; ++i) {
      Pose a = s.robot.pose, b = s.robot.pose;
      if (i < 3) { a.position[i] += h; b.position[i] -= h; }
      else { a.rpy[i - 3] += h; b.rpy[i - 3] -= h; }
      const Eigen::Vector2d fd = (project_world_point(s.K, a, s.mount, s.P)->pixel -
                                  project_world_point(s.K, b, s.mount, s.P)->pixel) / (2 * h);
      EXPECT_LT((fd - J.d_pose.col(i)).norm(), 1e-4 * (1 + J.d_pose.col(i).norm())) << "pose " << i;
      CameraMount ma = s.mount, mb = s.mount;
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[i % 3] = h;
      if (i < 3) { ma.t_BC += d; mb.t_BC -= d; }
      else { ma.R_BC = rotation_from_vector(d) * s.mount.R_BC; mb.R_BC = rotation_from_vector(-d) * s.mount.R_BC; }
      const Eigen::Vector2d fm = (project_world_point(s.K, s.robot.pose, ma, s.P)->pixel -
                                  project_world_point(s.K, s.robot.pose, mb, s.P)->pixel) / (2 * h);
      EXPECT_LT((fm - J.d_mount.col(i)).norm(), 1e-4 * (1 + J.d_mount.col(i).norm())) << "mount " << i;
    }
  }
}

TEST(Camera, IntrinsicsValidation) {
  EXPECT_TRUE(CameraIntrinsics::reference_simulated().validate().ok());
  EXPECT_TRUE(test_camera(true).validate().ok());
  CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  K.fx = -1;
  EXPECT_EQ(K.validate().code(), StatusCode::kInvalidArgument);
  K = CameraIntrinsics::reference_simulated();
  K.cy = std::nan("");
  EXPECT_EQ(K.validate().code(), StatusCode::kInvalidArgument);
  K = CameraIntrinsics::reference_simulated();
  K.width = 0;
  EXPECT_EQ(K.validate().code(), StatusCode::kInvalidArgument);
  K = CameraIntrinsics::reference_simulated();
  K.cx = 5000;
  EXPECT_EQ(K.validate().code(), StatusCode::kInvalidArgument);
  K = CameraIntrinsics::reference_simulated();
  K.k1 = -1.5;  // folds over inside the image
  const Status st = K.validate();
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("folds"), std::string::npos) << st.message();
}

TEST(Camera, RoundTripPointPixelRay) {
  std::mt19937_64 rng(8);
  double worst = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Scenario s = random_scenario(rng);
    auto p = project_world_point(s.K, s.robot.pose, s.mount, s.P);
    ASSERT_TRUE(p.ok());
    auto ray = pixel_to_world_ray(s.K, s.robot.pose, s.mount, p->pixel);
    ASSERT_TRUE(ray.has_value());
    const Eigen::Vector3d C = camera_in_world(s.robot.pose, s.mount).t;
    const Eigen::Vector3d dir = (s.P - C).normalized();
    const double angle = std::atan2(ray->cross(dir).norm(), ray->dot(dir));
    worst = std::max(worst, angle);
    EXPECT_LT(angle, 1e-9);
  }
  std::printf("[ round trip ] worst angle between ray and point: %.3g rad\n", worst);
}

}  // namespace
}  // namespace mcdt::testing
