// Tiling: every pixel covered, neighbours overlap, and the tiled ROI policy node.
#include <gtest/gtest.h>

#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/roi_set.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/testing/node_runner.hpp>
#include <mcdt/vision/tiling.hpp>

#include "tiled_roi.hpp"

namespace mcdt::vision {
namespace {

struct Case {
  int w, h, tw, th;
  double overlap;
};

class TilingCoverage : public ::testing::TestWithParam<Case> {};

TEST_P(TilingCoverage, EveryPixelCoveredWithTheOverlap) {
  const Case c = GetParam();
  auto tiles = tile_image(c.w, c.h, {c.tw, c.th, c.overlap});
  ASSERT_TRUE(tiles.ok());
  const int nx = tiles_along(c.w, c.tw, c.overlap), ny = tiles_along(c.h, c.th, c.overlap);
  ASSERT_EQ(int(tiles->size()), nx * ny);
  // Coverage per column and per row is enough: tiles form a grid.
  std::vector<int> cols(c.w, 0), rows(c.h, 0);
  for (int i = 0; i < nx; ++i) {
    const auto& t = (*tiles)[i];
    EXPECT_GE(t.x, 0);
    EXPECT_LE(t.x + t.width, c.w);
    for (int x = int(t.x); x < int(t.x + t.width); ++x) ++cols[x];
    if (i > 0) {
      const auto& p = (*tiles)[i - 1];
      EXPECT_GE(p.x + p.width - t.x, c.overlap * std::min(c.tw, c.w) - 1.0) << "tile " << i;
    }
  }
  for (int j = 0; j < ny; ++j) {
    const auto& t = (*tiles)[j * nx];
    EXPECT_GE(t.y, 0);
    EXPECT_LE(t.y + t.height, c.h);
    for (int y = int(t.y); y < int(t.y + t.height); ++y) ++rows[y];
  }
  for (int x = 0; x < c.w; ++x) ASSERT_GT(cols[x], 0) << "column " << x;
  for (int y = 0; y < c.h; ++y) ASSERT_GT(rows[y], 0) << "row " << y;
  // And the grid really is a grid (same x in every row).
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) EXPECT_EQ((*tiles)[j * nx + i].x, (*tiles)[i].x);
}

INSTANTIATE_TEST_SUITE_P(Sizes, TilingCoverage,
                         ::testing::Values(Case{640, 480, 300, 300, 0.2}, Case{2040, 1086, 300, 300, 0.2},
                                           Case{3840, 2160, 300, 300, 0.2}, Case{7680, 4320, 300, 300, 0.2},
                                           Case{250, 200, 300, 300, 0.2}, Case{1000, 700, 256, 192, 0.0},
                                           Case{1001, 301, 300, 300, 0.5}));

TEST(Tiling, CountsGrowWithThePixelCount) {
  EXPECT_EQ(tiles_along(640, 300, 0.2), 3);
  EXPECT_EQ(tiles_along(300, 300, 0.2), 1);
  EXPECT_EQ(tiles_along(301, 300, 0.2), 2);
  EXPECT_EQ(tiles_along(7680, 300, 0.2), 32);
  EXPECT_EQ(tiles_along(4320, 300, 0.2), 18);
  EXPECT_FALSE(tile_image(640, 480, {300, 300, 0.95}).ok());
  EXPECT_FALSE(tile_image(0, 480, {}).ok());
}

CameraInfo camera(int w, int h) {
  CameraInfo c;
  c.intrinsics.width = w;
  c.intrinsics.height = h;
  c.intrinsics.fx = c.intrinsics.fy = 1000;
  c.intrinsics.cx = w / 2.0;
  c.intrinsics.cy = h / 2.0;
  return c;
}

TEST(TiledRoiNode, EmitsTilesPlusTheWholeFrame) {
  auto r = testing::NodeRunner::create<TiledRoiNode>();
  ASSERT_TRUE(r.open().ok());
  r.set_input("camera", camera(2040, 1086));
  r.set_input("track", Track{}, Stamp{from_seconds(2), 5, 1});
  ASSERT_TRUE(r.process().ok());
  const RegionsOfInterest* set = r.last<RegionsOfInterest>("rois");
  ASSERT_NE(set, nullptr);
  EXPECT_EQ(set->image_width, 2040);
  EXPECT_EQ(int(set->regions.size()), 9 * 5 + 1);
  EXPECT_EQ(set->regions.back().origin, RegionOfInterest::Origin::kFullFrame);
  EXPECT_DOUBLE_EQ(set->regions.back().width, 2040);
  const RegionOfInterest* whole = r.last<RegionOfInterest>("roi");
  ASSERT_NE(whole, nullptr);
  EXPECT_DOUBLE_EQ(whole->height, 1086);
  EXPECT_EQ(r.outputs("rois").back().stamp().sequence, 5u);
}

TEST(TiledRoiNode, WithoutCameraItWaitsOrUsesTheParameters) {
  auto r = testing::NodeRunner::create<TiledRoiNode>();
  ASSERT_TRUE(r.open({{"full_frame_pass", false}}).ok());
  r.set_input("track", Track{});
  ASSERT_TRUE(r.process().ok());
  EXPECT_TRUE(r.last_did_not_run());

  auto q = testing::NodeRunner::create<TiledRoiNode>();
  ASSERT_TRUE(q.open({{"image_width", std::int64_t{640}}, {"image_height", std::int64_t{480}},
                      {"full_frame_pass", false}})
                  .ok());
  q.set_input("track", Track{});
  ASSERT_TRUE(q.process().ok());
  ASSERT_NE(q.last<RegionsOfInterest>("rois"), nullptr);
  EXPECT_EQ(q.last<RegionsOfInterest>("rois")->regions.size(), 3u * 2u);

  auto bad = testing::NodeRunner::create<TiledRoiNode>();
  EXPECT_FALSE(bad.open({{"image_width", std::int64_t{640}}}).ok());
}

}  // namespace
}  // namespace mcdt::vision
