// Search windows: sized for the height prior at their range, covering the visible ground,
// seeded order; the ground footprint.

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "mcdt/geometry/search_windows.hpp"
#include "scenario.hpp"

namespace mcdt::testing {
namespace {

struct View {
  double altitude;
  double yaw;
  bool distorted;
};

Pose pose_at(const View& v) {
  Pose p;
  p.position = {1.5, -2.0, v.altitude};
  p.rpy = {0.01, -0.02, v.yaw};
  return p;
}

/// The true box of a `h` m person standing at `feet`, seen side-on (as sim_world draws it).
std::optional<BoundingBox> person_box(const CameraIntrinsics& K, const Pose& pose, const CameraMount& mount,
                                      const Eigen::Vector3d& feet, double h) {
  const Eigen::Vector3d cam = camera_in_world(pose, mount).t;
  Eigen::Vector3d side(-(feet.y() - cam.y()), feet.x() - cam.x(), 0);
  side = side.normalized() * 0.225;
  const Eigen::Vector3d mid = feet + Eigen::Vector3d(0, 0, h / 2);
  auto head = project_world_point(K, pose, mount, feet + Eigen::Vector3d(0, 0, h));
  auto foot = project_world_point(K, pose, mount, feet);
  auto l = project_world_point(K, pose, mount, mid + side), r = project_world_point(K, pose, mount, mid - side);
  if (!head || !foot || !l || !r) return std::nullopt;
  const double cu = 0.5 * (head->pixel.x() + foot->pixel.x()), hw = 0.5 * std::abs(l->pixel.x() - r->pixel.x());
  return BoundingBox{head->pixel.y(), foot->pixel.y(), cu - hw, cu + hw};
}

bool inside_polygon(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector3d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

const View kViews[] = {{8.0, 0.0, false}, {12.0, 0.7, false}, {20.0, -2.0, true}, {12.0, 2.5, true}};

TEST(SearchWindows, APriorHeightPersonFillsThirtyFiveToFortyPercentAtEachWindowsRange) {
  for (const View& v : kViews) {
    const CameraIntrinsics K = test_camera(v.distorted);
    const CameraMount mount = CameraMount::reference();
    const Pose pose = pose_at(v);
    auto windows = search_windows(K, pose, mount);
    ASSERT_TRUE(windows.ok()) << windows.status().to_string();
    ASSERT_GE(windows->size(), 6u);
    double nearest = 1e9, farthest = 0;
    for (const SearchWindow& w : *windows) {
      // The person at the window's ground point, projected here on its own.
      auto box = person_box(K, pose, mount, w.ground, 1.69);
      ASSERT_TRUE(box.has_value());
      EXPECT_NEAR(box->height(), w.person_px, 1e-6);
      EXPECT_GE(w.rect.x, -1e-9);
      EXPECT_LE(w.rect.right(), K.width + 1e-9);
      EXPECT_GE(w.rect.y, -1e-9);
      EXPECT_LE(w.rect.bottom(), K.height + 1e-9);
      // A window cut by the image top is shorter, so the person fills more of it.
      const double fill = box->height() / w.rect.height;
      if (w.rect.y > 0) {
        EXPECT_GE(fill, 0.35) << "range " << w.range << " altitude " << v.altitude;
        EXPECT_LE(fill, 0.40) << "range " << w.range << " altitude " << v.altitude;
      } else {
        EXPECT_GE(fill, 0.35) << "range " << w.range;
      }
      nearest = std::min(nearest, w.range);
      farthest = std::max(farthest, w.range);
    }
    // Several ranges: from below the drone's altitude to more than 1.5 times it (within 40 m).
    EXPECT_LT(nearest, v.altitude) << v.altitude;
    EXPECT_GT(farthest, std::min(1.5 * v.altitude, 30.0)) << v.altitude;
    // Nearest band first.
    EXPECT_LE(windows->front().range, windows->back().range);
  }
}

TEST(SearchWindows, EveryVisiblePersonInTheFootprintIsWhollyInsideAWindowItFillsAtLeastThirtyPercent) {
  // 30 %: the relative height from which the paper's detector has its full chance.
  std::mt19937_64 rng(12);
  for (const View& v : kViews) {
    const CameraIntrinsics K = test_camera(v.distorted);
    const CameraMount mount = CameraMount::reference();
    const Pose pose = pose_at(v);
    SearchWindowOptions o;
    auto windows = search_windows(K, pose, mount, o);
    ASSERT_TRUE(windows.ok());
    const auto footprint = ground_footprint(K, pose, mount, o.max_range);
    ASSERT_EQ(footprint.size(), 64u);
    const Eigen::Vector3d cam = camera_in_world(pose, mount).t;
    std::uniform_real_distribution<double> coord(-45.0, 45.0);
    int visible = 0, missed = 0, outside_footprint = 0;
    for (int k = 0; k < 20000; ++k) {
      const Eigen::Vector3d feet(cam.x() + coord(rng), cam.y() + coord(rng), 0.0);
      if ((feet - cam).head<2>().norm() > o.max_range) continue;
      auto box = person_box(K, pose, mount, feet, 1.69);
      if (!box || box->top < 0 || box->left < 0 || box->bottom > K.height || box->right > K.width) continue;
      ++visible;
      // A wholly visible person stands on the footprint (its feet are seen).
      // (The polygon's edges are chords: 3 cm inside the max_range arc at most; a foot on
      // the image border is on the polygon.)
      const bool clear = (feet - cam).head<2>().norm() < o.max_range - 0.5 && box->bottom < K.height - 1;
      outside_footprint += clear && !inside_polygon(footprint, feet) ? 1 : 0;
      const bool found = std::any_of(windows->begin(), windows->end(), [&](const SearchWindow& w) {
        return w.rect.contains(*box) && box->height() >= 0.30 * w.rect.height;
      });
      missed += found ? 0 : 1;

    }
    EXPECT_GT(visible, 300) << v.altitude;
    EXPECT_EQ(missed, 0) << "altitude " << v.altitude << ": " << missed << " of " << visible;
    EXPECT_EQ(outside_footprint, 0) << v.altitude;
  }
}

TEST(SearchWindows, SeededOrderVisitsTheWindowNearestTheSeedFirst) {
  const CameraIntrinsics K = test_camera(false);
  const Pose pose = pose_at(kViews[1]);
  auto windows = search_windows(K, pose, CameraMount::reference());
  ASSERT_TRUE(windows.ok());
  const std::size_t pick = windows->size() / 2;
  const auto order = search_order(*windows, (*windows)[pick].ground + Eigen::Vector3d(0.1, 0.1, 0.9));
  ASSERT_EQ(order.size(), windows->size());
  EXPECT_EQ(order.front(), pick);
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i);  // a permutation
  const auto plain = search_order(*windows, std::nullopt);
  for (std::size_t i = 0; i < plain.size(); ++i) EXPECT_EQ(plain[i], i);
}

TEST(SearchWindows, NoGroundInViewGivesNoWindowsAndBadInputIsRefused) {
  const CameraIntrinsics K = test_camera(false);
  Pose up = pose_at(kViews[0]);
  up.rpy = {0, -1.2, 0};  // nose 69 deg up: the 45 deg camera looks 24 deg above the horizon
  auto none = search_windows(K, up, CameraMount::reference());
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
  EXPECT_FALSE(ground_point(K, up, CameraMount::reference(), {1020, 543}).has_value());

  Pose bad = pose_at(kViews[0]);
  bad.position.x() = std::nan("");
  EXPECT_EQ(search_windows(K, bad, CameraMount::reference()).status().code(), StatusCode::kInvalidArgument);
  SearchWindowOptions o;
  o.fill = 0;
  EXPECT_EQ(search_windows(K, pose_at(kViews[0]), CameraMount::reference(), o).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mcdt::testing
