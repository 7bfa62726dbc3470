// ROI policies: closed-loop containment of a simulated walk, fallbacks, ablation nodes.
#include <cstdio>

#include <gtest/gtest.h>

#include "sim_support.hpp"

namespace mcdt::simtest {
namespace {

TEST(ActiveRoi, ContainsTheTruePersonInAtLeast99PercentOfFrames) {
  int frames = 0, contained = 0, track_rois = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SimOptions o;
    o.seed = seed;
    o.duration = 120.0;
    SimResult r = run_cooperative_sim(o);
    for (const auto& f : r.failures) ADD_FAILURE() << f;
    std::printf("[ active_roi ] seed %llu: %d/%d frames contained (%.2f %%), %d ROIs from the track, "
                "%d detections, fused RMS 3D %.3f m 2D %.3f m\n",
                (unsigned long long)seed, r.contained, r.frames, 100.0 * r.contained / std::max(1, r.frames),
                r.track_rois, r.detections, r.rms3, r.rms2);
    frames += r.frames;
    contained += r.contained;
    track_rois += r.track_rois;
  }
  const double share = double(contained) / frames;
  std::printf("[ active_roi ] total: %d/%d = %.2f %% contained (k = 3), %d track ROIs\n", contained, frames,
              100.0 * share, track_rois);
  EXPECT_GE(share, 0.99);
  EXPECT_GT(track_rois, frames * 0.9) << "the ROI should come from the track almost always";
}

TEST(FullFrame, AlwaysTheWholeImageAndContainsEverything) {
  SimOptions o;
  o.roi = RoiMode::kFullFrame;
  o.duration = 30.0;
  SimResult r = run_cooperative_sim(o);
  for (const auto& f : r.failures) ADD_FAILURE() << f;
  EXPECT_EQ(r.contained, r.frames);
  std::printf("[ full_frame ] %d frames, %d detections, fused RMS 3D %.3f m\n", r.frames, r.detections, r.rms3);
}

struct RoiFixture : ::testing::Test {
  CameraInfo cam = reference_camera();
  PoseWithCovariance pose;
  void SetUp() override {
    pose.pose = observer_pose({0, 0, 0.845}, 0.0);
    pose.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-5, 1e-5, 1e-5;
  }
  Track good_track(TimeNs t) const {
    Track tr;
    tr.initialized = true;
    tr.time = t;
    tr.last_update = t;
    tr.state << 0, 0, 0.845, 0, 0, 0;
    tr.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 0.05;
    return tr;
  }
  NodeRunner open_active() {
    NodeRunner r = NodeRunner::create<nodes::ActiveRoiNode>();
    EXPECT_TRUE(r.open().ok());
    r.set_input("pose", pose);
    r.set_input("camera", cam);
    return r;
  }
  static bool whole_image(const RegionOfInterest& roi, const CameraInfo& c) {
    return roi.x == 0 && roi.y == 0 && roi.width == c.intrinsics.width && roi.height == c.intrinsics.height;
  }
};

TEST_F(RoiFixture, TrackRoiIsSmallAndContainsThePerson) {
  NodeRunner r = open_active();
  r.set_input("track", good_track(from_seconds(1.0)), Stamp{from_seconds(1.0), 1, 1});
  r.set_now(from_seconds(1.0));
  ASSERT_TRUE(r.process().ok());
  const RegionOfInterest* roi = r.last<RegionOfInterest>("roi");
  ASSERT_NE(roi, nullptr);
  EXPECT_EQ(roi->origin, RegionOfInterest::Origin::kTrack);
  EXPECT_LT(roi->height, cam.intrinsics.height);
  EXPECT_NEAR(roi->width / roi->height, 4.0 / 3.0, 1e-9);
  auto tb = true_box(cam, pose.pose, {0, 0, 0.845}, 1.69);
  ASSERT_TRUE(tb);
  EXPECT_TRUE(inside(*roi, *tb));
}

TEST_F(RoiFixture, FallsBackToTheWholeImageWhenUninitializedLostBehindOrInvalid) {
  // Uninitialized.
  {
    NodeRunner r = open_active();
    Track tr = good_track(0);
    tr.initialized = false;
    r.set_input("track", tr);
    ASSERT_TRUE(r.process().ok());
    ASSERT_NE(r.last<RegionOfInterest>("roi"), nullptr);
    EXPECT_EQ(r.last<RegionOfInterest>("roi")->origin, RegionOfInterest::Origin::kFallback);
    EXPECT_TRUE(whole_image(*r.last<RegionOfInterest>("roi"), cam));
    EXPECT_EQ(r.node<nodes::ActiveRoiNode>().stats().fallback_reasons.at("uninitialized"), 1u);
  }
  // Lost: not updated for more than lost_timeout_s (3 s).
  {
    NodeRunner r = open_active();
    r.set_input("track", good_track(from_seconds(1.0)));
    r.set_now(from_seconds(4.5));
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(whole_image(*r.last<RegionOfInterest>("roi"), cam));
    EXPECT_EQ(r.node<nodes::ActiveRoiNode>().stats().fallback_reasons.at("lost"), 1u);
  }
  // Behind the camera: the person behind the observer.
  {
    NodeRunner r = open_active();
    Track tr = good_track(0);
    tr.state.head<3>() = pose.pose.position + Eigen::Vector3d(10, 0, -7);  // the observer faces -x
    r.set_input("track", tr);
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(whole_image(*r.last<RegionOfInterest>("roi"), cam));
    EXPECT_EQ(r.node<nodes::ActiveRoiNode>().stats().fallback_reasons.count("behind_camera"), 1u)
        << r.node<nodes::ActiveRoiNode>().stats().last_reason;
  }
  // Off image: far to the side.
  {
    NodeRunner r = open_active();
    Track tr = good_track(0);
    tr.state.head<3>() = Eigen::Vector3d(0, 40, 0.845);
    r.set_input("track", tr);
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(whole_image(*r.last<RegionOfInterest>("roi"), cam));
    EXPECT_EQ(r.node<nodes::ActiveRoiNode>().stats().fallbacks, 1u);
  }
  // NaN state and non-PSD covariance: fallback, counted as invalid.
  {
    NodeRunner r = open_active();
    Track tr = good_track(0);
    tr.state[0] = std::nan("");
    r.set_input("track", tr);
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(whole_image(*r.last<RegionOfInterest>("roi"), cam));
    Track tr2 = good_track(0);
    tr2.covariance(0, 0) = -1;
    r.set_input("track", tr2);
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(whole_image(*r.last<RegionOfInterest>("roi"), cam));
    EXPECT_EQ(r.node<nodes::ActiveRoiNode>().stats().fallback_reasons.at("invalid_track"), 2u);
  }
  // No camera: no image size, did not run.
  {
    NodeRunner r = NodeRunner::create<nodes::ActiveRoiNode>();
    ASSERT_TRUE(r.open().ok());
    r.set_input("track", good_track(0));
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(r.last_did_not_run());
    EXPECT_NE(r.last_did_not_run_reason().find("camera"), std::string::npos);
  }
}

TEST_F(RoiFixture, FullFrameAndFixedCrop) {
  NodeRunner ff = NodeRunner::create<nodes::FullFrameNode>();
  ASSERT_TRUE(ff.open().ok());
  ff.set_input("camera", cam);
  ff.set_input("track", good_track(0));
  ASSERT_TRUE(ff.process().ok());
  ASSERT_NE(ff.last<RegionOfInterest>("roi"), nullptr);
  EXPECT_TRUE(whole_image(*ff.last<RegionOfInterest>("roi"), cam));
  EXPECT_EQ(ff.last<RegionOfInterest>("roi")->origin, RegionOfInterest::Origin::kFullFrame);

  NodeRunner fc = NodeRunner::create<nodes::FixedCropNode>();
  ASSERT_TRUE(fc.open().ok());  // centred 4:3 of the full height: 1448 x 1086
  fc.set_input("camera", cam);
  fc.set_input("track", good_track(0));
  ASSERT_TRUE(fc.process().ok());
  const RegionOfInterest* roi = fc.last<RegionOfInterest>("roi");
  ASSERT_NE(roi, nullptr);
  EXPECT_EQ(roi->origin, RegionOfInterest::Origin::kFixed);
  EXPECT_NEAR(roi->height, 1086, 1e-9);
  EXPECT_NEAR(roi->width, 1448, 1e-9);
  EXPECT_NEAR(roi->x, (2040 - 1448) / 2.0, 1e-9);

  NodeRunner corner = NodeRunner::create<nodes::FixedCropNode>();
  ASSERT_TRUE(corner.open({{"center_u", 1.0}, {"center_v", 0.0}, {"height_fraction", 0.3}}).ok());
  corner.set_input("camera", cam);
  corner.set_input("track", good_track(0));
  ASSERT_TRUE(corner.process().ok());
  roi = corner.last<RegionOfInterest>("roi");
  ASSERT_NE(roi, nullptr);
  EXPECT_NEAR(roi->y, 0, 1e-9);                     // moved inside, not shrunk
  EXPECT_NEAR(roi->x + roi->width, 2040, 1e-9);
  EXPECT_NEAR(roi->height, 0.3 * 1086, 1e-9);
}

}  // namespace
}  // namespace mcdt::simtest
