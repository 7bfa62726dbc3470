// The scene renderer (sdk vision/render.hpp): geometry of the pasted person and of the
// horizon against the camera model, determinism, 8K, and hog_people on rendered frames.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include <mcdt/geometry/pinhole.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/frame.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/testing/node_runner.hpp>
#include <mcdt/vision/boxes.hpp>
#include <mcdt/vision/render.hpp>

#include "hog_people.hpp"
#include "sim_camera_node.hpp"

namespace mcdt::vision {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraMount;
using geometry::Pose;

std::string vtest_path() {
  const std::string p = MCDT_VTEST_AVI;
  return p.empty() ? find_vtest_avi() : p;
}

#define REQUIRE_VTEST()                                                                                 \
  if (vtest_path().empty())                                                                             \
  GTEST_SKIP() << "vtest.avi not found (apt install opencv-doc, then re-run cmake): the renderer uses " \
                  "the drawn silhouette, which HOG is not expected to find"

CameraIntrinsics camera(int width, int height) {
  CameraIntrinsics K;
  K.width = width;
  K.height = height;
  K.fx = K.fy = 1470.33 * width / 2040.0;
  K.cx = 0.5 * width - 0.5;
  K.cy = 0.5 * height - 0.5;
  return K;
}

SceneRenderer renderer(PersonSprite sprite, std::uint64_t seed = 1) {
  SceneRenderer::Options o;
  o.ground.seed = seed;
  o.sprite = sprite;
  o.vtest_path = vtest_path();
  auto r = SceneRenderer::create(o);
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return std::move(*r);
}

/// Camera 8 m up at the origin facing east, pitched to look at a point `d` m ahead at
/// mid-person height.
struct Shot {
  Pose pose;
  CameraMount mount;
};
Shot shot_at(double d, double yaw = 0) {
  Shot s;
  s.pose.position = {0, 0, 8};
  s.pose.rpy = {0, 0, yaw};
  s.mount = CameraMount::pitched_down(std::atan2(8.0 - 0.85, d), Eigen::Vector3d::Zero());
  return s;
}

/// First and last rows where `a` and `b` differ (max channel difference > thr).
std::pair<int, int> changed_rows(const cv::Mat& a, const cv::Mat& b, int thr = 25) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  std::vector<cv::Mat> ch;
  cv::split(diff, ch);
  cv::Mat m = cv::max(cv::max(ch[0], ch[1]), ch[2]) > thr;
  int top = -1, bottom = -1;
  for (int y = 0; y < m.rows; ++y)
    if (cv::countNonZero(m.row(y)) > 0) {
      if (top < 0) top = y;
      bottom = y;
    }
  return {top, bottom};
}

void check_person_rows(const SceneRenderer& r, const CameraIntrinsics& K, double d, double tol = 2.0) {
  // Feet on grass, between the paths (every 8 m): the pixel difference sees the person.
  Shot s = shot_at(d, 0.4);
  RenderPerson person{{20.3, 3.6, 0}, 1.72};
  s.pose.position.head<2>() = person.feet.head<2>() - d * Eigen::Vector2d(std::cos(0.4), std::sin(0.4));
  s.pose.position.x() += 0.3;  // person a little off the image centre
  auto with = r.render(K, s.pose, s.mount, &person);
  auto without = r.render(K, s.pose, s.mount, nullptr);
  ASSERT_TRUE(with.ok() && without.ok());
  ASSERT_TRUE(with->person_drawn);
  // The camera model's projections of head and feet.
  auto ph = geometry::project_world_point(K, s.pose, s.mount, person.feet + Eigen::Vector3d(0, 0, person.height));
  auto pf = geometry::project_world_point(K, s.pose, s.mount, person.feet);
  ASSERT_TRUE(ph.ok() && pf.ok());
  EXPECT_NEAR(with->head_v, ph->pixel.y(), 1e-9);
  EXPECT_NEAR(with->feet_v, pf->pixel.y(), 1e-9);
  auto [top, bottom] = changed_rows(with->image, without->image);
  ASSERT_GE(top, 0) << "the person changed no pixel";
  // Rows whose centre lies inside [head_v - 0.5, feet_v + 0.5) (edge convention).
  EXPECT_NEAR(top, ph->pixel.y(), tol) << r.sprite().source << " at " << d << " m, " << K.width << "x" << K.height;
  EXPECT_NEAR(bottom, pf->pixel.y(), tol) << r.sprite().source << " at " << d << " m, " << K.width << "x" << K.height;
}

TEST(Render, PersonHeadAndFeetRowsMatchTheProjections) {
  const SceneRenderer sil = renderer(PersonSprite::kSilhouette);
  for (double d : {8.0, 16.0, 40.0}) {
    check_person_rows(sil, camera(2040, 1086), d);
    check_person_rows(sil, camera(3840, 2160), d);
  }
}

TEST(Render, VtestPersonHeadAndFeetRowsMatchTheProjections) {
  REQUIRE_VTEST();
  for (PersonSprite sp : {PersonSprite::kVtest0, PersonSprite::kVtest1}) {
    const SceneRenderer r = renderer(sp);
    ASSERT_TRUE(r.sprite_from_video());
    // vtest1's dark shoes differ from vtest's grass (the mask) but barely from ours, so
    // the pixel difference loses their last ~1.5 sprite rows: 4 px there, 2 px for vtest0.
    for (double d : {8.0, 12.0, 24.0}) check_person_rows(r, camera(2040, 1086), d, sp == PersonSprite::kVtest0 ? 2.0 : 4.0);
  }
}

TEST(Render, HorizonRowMatchesTheCameraModel) {
  const SceneRenderer r = renderer(PersonSprite::kSilhouette);
  const CameraIntrinsics K = camera(2040, 1086);
  Pose pose;
  pose.position = {3, -2, 8};
  pose.rpy = {0.03, 0.0, 1.1};  // a little roll: the horizon is tilted
  const CameraMount mount = CameraMount::pitched_down(5.0 * M_PI / 180.0, {0.18, 0, -0.07});
  auto img = r.render(K, pose, mount, nullptr);
  ASSERT_TRUE(img.ok());
  for (double u : {10.0, 500.0, 1020.0, 1700.0, 2030.0}) {
    auto h = horizon_row(K, pose, mount, u);
    ASSERT_TRUE(h.has_value());
    ASSERT_GT(*h, 5);
    ASSERT_LT(*h, K.height - 5);
    // The camera model: the ray through (u, h) is horizontal.
    auto ray = geometry::pixel_to_world_ray(K, pose, mount, {u, *h});
    ASSERT_TRUE(ray.has_value());
    EXPECT_NEAR(ray->z(), 0.0, 1e-9);
    // Sky (blue over green) 2 rows above, ground (green >= blue) 2 rows below.
    const cv::Vec3b above = img->image.at<cv::Vec3b>(int(std::floor(*h)) - 2, int(u));
    const cv::Vec3b below = img->image.at<cv::Vec3b>(int(std::ceil(*h)) + 2, int(u));
    EXPECT_GT(int(above[0]), int(above[1]) + 15) << "u " << u << " horizon " << *h;
    EXPECT_GE(int(below[1]), int(below[0])) << "u " << u << " horizon " << *h;
  }
}

TEST(Render, SameSeedSameBytesOtherSeedOtherImage) {
  const CameraIntrinsics K = camera(1020, 543);
  const Shot s = shot_at(12);
  RenderPerson person{{12, 0, 0}, 1.7};
  auto a = renderer(PersonSprite::kAuto, 5).render(K, s.pose, s.mount, &person);
  auto b = renderer(PersonSprite::kAuto, 5).render(K, s.pose, s.mount, &person);
  auto c = renderer(PersonSprite::kAuto, 6).render(K, s.pose, s.mount, &person);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->image.size(), b->image.size());
  EXPECT_EQ(cv::norm(a->image, b->image, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a->image, c->image, cv::NORM_L1) / double(a->image.total()), 1.0);
}

TEST(Render, Renders8K) {
  const SceneRenderer r = renderer(PersonSprite::kAuto);
  const CameraIntrinsics K = camera(7680, 4320);
  const Shot s = shot_at(24);
  RenderPerson person{{24, 0, 0}, 1.7};
  auto img = r.render(K, s.pose, s.mount, &person);
  ASSERT_TRUE(img.ok()) << img.status().to_string();
  EXPECT_EQ(img->image.cols, 7680);
  EXPECT_EQ(img->image.rows, 4320);
  EXPECT_EQ(img->image.type(), CV_8UC3);
  EXPECT_TRUE(img->person_drawn);
  std::printf("7680x4320 render: %.0f ms\n", img->render_ms);
}

TEST(Render, RejectsBadInput) {
  const SceneRenderer r = renderer(PersonSprite::kSilhouette);
  CameraIntrinsics K = camera(640, 480);
  K.fx = -1;
  EXPECT_FALSE(r.render(K, shot_at(8).pose, shot_at(8).mount, nullptr).ok());
  SceneRenderer::Options o;
  o.ground.tile_px = 1000;
  EXPECT_FALSE(SceneRenderer::create(o).ok());
  o = {};
  o.sprite = PersonSprite::kVtest0;
  o.vtest_path = "/nonexistent/vtest.avi";
  auto bad = SceneRenderer::create(o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kNotFound);
  // `auto` without the video falls back to the drawn silhouette.
  o.sprite = PersonSprite::kAuto;
  auto fallback = SceneRenderer::create(o);
  ASSERT_TRUE(fallback.ok());
  EXPECT_FALSE(fallback->sprite_from_video());
  EXPECT_EQ(fallback->sprite().source, "silhouette");
  EXPECT_FALSE(parse_person_sprite("tree").ok());
}

// hog_people on the active ROI (true box, 3 sigma-like margins: 2x the person's height,
// 4:3) of a 2040x1086 frame finds the rendered vtest walker at 8 to 12 m.
TEST(Render, HogFindsTheRenderedPersonAt8To12mInAnActiveRoi) {
  REQUIRE_VTEST();
  const SceneRenderer r = renderer(PersonSprite::kVtest0, 3);
  const CameraIntrinsics K = camera(2040, 1086);
  auto node = testing::NodeRunner::create<DetectorNode<HogPeople>>();
  ASSERT_TRUE(node.open().ok());
  int found = 0, total = 0;
  for (double d : {8.0, 10.0, 12.0})
    for (double yaw : {0.0, 1.3, 2.6}) {
      const Shot s = shot_at(d, yaw);
      const Eigen::Vector3d dir(std::cos(yaw), std::sin(yaw), 0);
      RenderPerson person{d * dir, 1.7};
      auto img = r.render(K, s.pose, s.mount, &person);
      ASSERT_TRUE(img.ok() && img->person_drawn);
      const double h = img->feet_v - img->head_v;
      Box truth{img->centre_u - 0.5 * h * 0.45 / 1.7, img->head_v, img->centre_u + 0.5 * h * 0.45 / 1.7, img->feet_v};
      const double rh = 2.0 * h, rw = rh * 4.0 / 3.0;
      RegionOfInterest roi{img->centre_u - rw / 2, 0.5 * (img->head_v + img->feet_v) - rh / 2, rw, rh,
                           RegionOfInterest::Origin::kTrack};
      node.set_input("roi", roi);
      node.set_input("image", Frame{img->image, "bgr8", "render"});
      ASSERT_TRUE(node.process().ok());
      const Detections* det = node.last<Detections>("detections");
      ASSERT_NE(det, nullptr);
      double best = 0;
      for (const Box& b : det->boxes) best = std::max(best, iou(b, truth));
      ++total;
      if (best >= 0.5) ++found;
      std::printf("d %.0f m yaw %.1f: person %.0f px, %zu boxes, best IoU %.2f\n", d, yaw, h, det->boxes.size(), best);
    }
  EXPECT_GE(found, total - 1) << "HOG found the rendered person in " << found << " of " << total << " frames";
}

// The sim_camera node: one frame per view, the view's stamp, the CameraInfo's size (or
// scaled), and the camera info it rendered with.
TEST(SimCamera, RendersOneFramePerViewWithItsStamp) {
  auto r = testing::NodeRunner::create<sim::SimCameraNode>();
  ASSERT_TRUE(r.open({{"scale", 0.5}, {"sprite", std::string("silhouette")}}).ok());
  CameraInfo cam{"cam1", CameraIntrinsics::reference_simulated(), CameraMount::reference()};
  r.set_input("camera", cam);
  SimulatedView view;
  view.true_pose.position = {-8, 0, 8};
  view.person_position = {0, 0, 0.85};
  view.image_width = 2040;
  view.image_height = 1086;
  r.set_input("view", view, Stamp{from_seconds(2.5), 42, 1});
  ASSERT_TRUE(r.process().ok());
  const Frame* f = r.last<Frame>("image");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->image.cols, 1020);
  EXPECT_EQ(f->image.rows, 543);
  EXPECT_EQ(f->encoding, "bgr8");
  EXPECT_EQ(f->camera_id, "cam1");
  EXPECT_EQ(r.outputs("image").back().stamp().sequence, 42u);
  EXPECT_EQ(r.outputs("image").back().stamp().robot_id, 1u);
  const CameraInfo* out = r.last<CameraInfo>("camera_out");
  ASSERT_NE(out, nullptr);
  EXPECT_NEAR(out->intrinsics.fx, 1470.33 / 2, 1e-9);
  EXPECT_NEAR(out->intrinsics.cx, 510.0, 1e-9);  // (1020.5 + 0.5) / 2 - 0.5
  // The second frame does not repeat the camera info.
  r.set_input("view", view, Stamp{from_seconds(2.6), 43, 1});
  ASSERT_TRUE(r.process().ok());
  EXPECT_EQ(r.last<CameraInfo>("camera_out"), nullptr);
  // No camera info yet: did_not_run.
  auto r2 = testing::NodeRunner::create<sim::SimCameraNode>();
  ASSERT_TRUE(r2.open({{"sprite", std::string("silhouette")}}).ok());
  r2.set_input("view", view);
  ASSERT_TRUE(r2.process().ok());
  EXPECT_TRUE(r2.last_did_not_run());
  EXPECT_FALSE(r2.open({{"width", std::int64_t{100}}}).ok());
}

}  // namespace
}  // namespace mcdt::vision
