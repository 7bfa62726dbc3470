// active_roi's footprint search: one window per detector run, paced by the detector's
// output, nearest first or nearest a lost track's last estimate; tentative tracks steer.
#include <set>

#include <gtest/gtest.h>

#include <mcdt/geometry/search_windows.hpp>

#include "sim_support.hpp"

namespace mcdt::simtest {
namespace {

struct SearchFixture : ::testing::Test {
  CameraInfo cam = reference_camera();
  PoseWithCovariance pose;
  void SetUp() override { pose.pose = observer_pose({0, 0, 0.845}, 0.0, 14.0, 12.0); }
  NodeRunner open_search() {
    NodeRunner r = NodeRunner::create<nodes::ActiveRoiNode>();
    EXPECT_TRUE(r.open({{"search", std::string("footprint")}}).ok());
    r.set_input("pose", pose);
    r.set_input("camera", cam);
    return r;
  }
  /// The detector looked at `roi` in a frame captured at t.
  static void looked_at(NodeRunner& r, const RegionOfInterest& roi, TimeNs t) {
    Detections d;
    d.roi = roi;
    r.set_input("detections", d, Stamp{t, 0, 1});
  }
};

TEST_F(SearchFixture, OneWindowPerDetectorRunEveryWindowOncePerCycleNearestFirst) {
  NodeRunner r = open_search();
  auto windows = geometry::search_windows(cam.intrinsics, pose.pose, cam.mount);
  ASSERT_TRUE(windows.ok());
  const std::size_t n = windows->size();
  ASSERT_GT(n, 10u);
  std::vector<RegionOfInterest> seen;
  TimeNs t = 0;
  // The detector's last frame, before the search: it paces the cycle from now on.
  looked_at(r, RegionOfInterest{0, 0, 2040, 1086, RegionOfInterest::Origin::kFallback}, t);
  for (std::size_t k = 0; k < 2 * n; ++k) {
    r.set_now(t);
    r.set_input("track", Track{}, Stamp{t, k, 1});
    ASSERT_TRUE(r.process().ok());
    const RegionOfInterest roi = *r.last<RegionOfInterest>("roi");
    EXPECT_EQ(roi.origin, RegionOfInterest::Origin::kSearch);
    // A second call before the detector has used the window (a teammate's track
    // message) keeps it.
    r.set_input("track", Track{}, Stamp{t, k, 1});
    ASSERT_TRUE(r.process().ok());
    EXPECT_EQ(r.last<RegionOfInterest>("roi")->x, roi.x);
    EXPECT_EQ(r.last<RegionOfInterest>("roi")->y, roi.y);
    seen.push_back(roi);
    t += from_millis(257);
    looked_at(r, roi, t - from_millis(100));
  }
  // The first window is the nearest band's; the cycle visits all n windows, then again.
  EXPECT_NEAR(seen[0].y + seen[0].height, cam.intrinsics.height, 1e-6);
  std::set<std::pair<long, long>> distinct;
  for (std::size_t k = 0; k < n; ++k) distinct.insert({std::lround(seen[k].x), std::lround(seen[k].y)});
  EXPECT_EQ(distinct.size(), n);
  for (std::size_t k = 0; k < n; ++k) EXPECT_NEAR(seen[k].x, seen[k + n].x, 1e-6);
  // The person (14 m / 12 m) is inside a window it fills at least 30 % of.
  auto tb = true_box(cam, pose.pose, {0, 0, 0.845}, 1.69);
  ASSERT_TRUE(tb);
  int holding = 0;
  for (std::size_t k = 0; k < n; ++k) holding += inside(seen[k], *tb) && tb->height() >= 0.3 * seen[k].height;
  EXPECT_GE(holding, 1);
}

TEST_F(SearchFixture, ALostTracksLastEstimateIsSearchedFirstAndATentativeTrackIsFollowed) {
  NodeRunner r = open_search();
  Track lost;
  lost.status = TrackStatus::kSearch;
  lost.has_estimate = true;
  lost.track_id = 4;
  lost.state << 3, 4, 0.845, 0, 0, 0;
  lost.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 0.5;
  r.set_input("track", lost);
  ASSERT_TRUE(r.process().ok());
  const RegionOfInterest first = *r.last<RegionOfInterest>("roi");
  EXPECT_EQ(first.origin, RegionOfInterest::Origin::kSearch);
  auto c = geometry::project_world_point(cam.intrinsics, pose.pose, cam.mount, {3, 4, 0.845});
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(inside(first, BoundingBox{c->pixel.y(), c->pixel.y(), c->pixel.x(), c->pixel.x()}))
      << "the window nearest the last estimate comes first";

  Track tentative = lost;
  tentative.status = TrackStatus::kTentative;
  tentative.time = tentative.last_update = 0;
  r.set_input("track", tentative);
  ASSERT_TRUE(r.process().ok());
  EXPECT_EQ(r.last<RegionOfInterest>("roi")->origin, RegionOfInterest::Origin::kTrack);
  EXPECT_TRUE(inside(*r.last<RegionOfInterest>("roi"), BoundingBox{c->pixel.y(), c->pixel.y(), c->pixel.x(), c->pixel.x()}));
}

}  // namespace
}  // namespace mcdt::simtest
