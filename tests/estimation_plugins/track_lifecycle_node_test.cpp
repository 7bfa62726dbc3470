// ekf_decel's track life: ghosts that do not repeat are never confirmed, a person who
// does is confirmed on the M-th frame, a confirmed track is lost after T without updates
// (search again, seeded by the last estimate), off-the-ground tracks are not confirmed.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sim_support.hpp"

namespace mcdt::simtest {
namespace {

constexpr std::uint32_t kOwn = 1;
constexpr double kFrame = 0.257;  // the paper's detector: 3.89 Hz

NodeRunner tracker() {
  NodeRunner r = NodeRunner::create<nodes::EkfDecelNode>();
  NodeContext c;
  c.node_name = "mav1/tracker";
  c.robot_id = kOwn;
  EXPECT_TRUE(r.open({}, c).ok());
  return r;
}

/// One detector frame of robot `robot`: no box, or one at `z`.
const Track& frame(NodeRunner& r, double t, std::optional<Eigen::Vector3d> z, std::uint32_t robot = kOwn,
                   const Eigen::Matrix3d& Q = Eigen::Vector3d(0.5, 0.5, 0.2).asDiagonal()) {
  WorldMeasurements wm;
  wm.robot_id = robot;
  if (z) wm.measurements.push_back({*z, Q, 0.8f});
  r.set_input("measurements", wm, Stamp{from_seconds(t), 0, robot});
  EXPECT_TRUE(r.process().ok());
  return *r.last<Track>("track");
}

TEST(TrackLife, AGhostThatDoesNotRepeatIsNeverConfirmed) {
  // Every other frame a false box somewhere else (5-30 m away from the last one, any
  // height up to 4 m), on 20 seeds x 120 s: each ghost starts a track that never gets a
  // second agreeing detection.
  std::uint64_t ghosts = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> dist(5.0, 30.0), angle(0, 2 * M_PI), z(0.0, 4.0);
    NodeRunner r = tracker();
    Eigen::Vector3d last(0, 0, 1);
    for (int k = 0; k * kFrame < 120.0; ++k) {
      std::optional<Eigen::Vector3d> box;
      if (k % 2 == 0) {
        const double d = dist(rng), a = angle(rng);
        last = Eigen::Vector3d(last.x() + d * std::cos(a), last.y() + d * std::sin(a), z(rng));
        box = last;
        ++ghosts;
      }
      const Track& t = frame(r, k * kFrame, box);
      ASSERT_NE(t.status, TrackStatus::kConfirmed) << "seed " << seed << " frame " << k;
      ASSERT_FALSE(t.initialized);
    }
    const auto& s = r.node<nodes::EkfDecelNode>().stats();
    EXPECT_EQ(s.confirmations, 0u);
    EXPECT_GT(s.tentative_deleted, 100u);
  }
  EXPECT_GT(ghosts, 4000u);
}

TEST(TrackLife, APersonSeenEveryFrameIsConfirmedOnTheMthFrameAndItsFramesFromATeammateCountToo) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    NodeRunner r = tracker();
    auto person = [&](double t) { return Eigen::Vector3d(3 + 1.2 * t + n(rng), -4 + n(rng), 0.845 + 0.3 * n(rng)); };
    // Two empty frames (searching), then the person in every frame.
    EXPECT_EQ(frame(r, 0, std::nullopt).status, TrackStatus::kSearch);
    EXPECT_EQ(frame(r, kFrame, std::nullopt).status, TrackStatus::kSearch);
    EXPECT_EQ(frame(r, 2 * kFrame, person(2 * kFrame)).status, TrackStatus::kTentative);
    EXPECT_EQ(frame(r, 3 * kFrame, person(3 * kFrame)).status, TrackStatus::kTentative);
    const Track& t = frame(r, 4 * kFrame, person(4 * kFrame));
    EXPECT_EQ(t.status, TrackStatus::kConfirmed) << "M = 3";
    EXPECT_TRUE(t.initialized);
    EXPECT_EQ(t.track_id, 1u);
  }
  // A teammate's empty frames are not misses; its hits are hits.
  NodeRunner r = tracker();
  const Eigen::Vector3d p(2, 2, 0.85);
  frame(r, 0.0, p);
  for (int k = 0; k < 6; ++k) frame(r, 0.05 + 0.01 * k, std::nullopt, 2);
  EXPECT_EQ(r.last<Track>("track")->status, TrackStatus::kTentative);
  frame(r, 0.13, p, 2);
  EXPECT_EQ(frame(r, 0.257, p).status, TrackStatus::kConfirmed);
}

TEST(TrackLife, AConfirmedTrackIsLostAfterTWithoutUpdatesAndSeedsTheSearch) {
  NodeRunner r = tracker();
  const Eigen::Vector3d p(6, 1, 0.85);
  int k = 0;
  for (; k < 12; ++k) frame(r, k * kFrame, p);
  ASSERT_TRUE(r.last<Track>("track")->initialized);
  const double last = (k - 1) * kFrame;
  // Empty frames: confirmed up to T = 2 s after the last update, lost after.
  for (;; ++k) {
    const double t = k * kFrame;
    const Track& tr = frame(r, t, std::nullopt);
    if (t - last <= 2.0) {
      ASSERT_EQ(tr.status, TrackStatus::kConfirmed) << t - last;
      continue;
    }
    EXPECT_EQ(tr.status, TrackStatus::kSearch);
    EXPECT_FALSE(tr.initialized);
    EXPECT_TRUE(tr.has_estimate) << "the last estimate seeds the search";
    EXPECT_LT((tr.state.head<3>() - p).norm(), 0.3);
    EXPECT_EQ(tr.last_update, from_seconds(last));
    break;
  }
  EXPECT_EQ(r.node<nodes::EkfDecelNode>().stats().lost, 1u);
  // The person again: a new track, tentative first.
  const Track& again = frame(r, (k + 1) * kFrame, p);
  EXPECT_EQ(again.status, TrackStatus::kTentative);
  EXPECT_EQ(again.track_id, 2u);
}

TEST(TrackLife, ADetectionThatRepeatsOffTheGroundIsNotConfirmed) {
  // A lamp 4 m up detected in every frame: its centroid is 3.2 m above where a person's
  // would be, outside the ground gate (ground known to 1 m^2): deleted after N frames.
  NodeRunner r = tracker();
  for (int k = 0; k < 40; ++k) {
    const Track& t = frame(r, k * kFrame, Eigen::Vector3d(5, 5, 4.0));
    ASSERT_FALSE(t.initialized) << k;
  }
  const auto& s = r.node<nodes::EkfDecelNode>().stats();
  EXPECT_GT(s.not_grounded, 0u);
  EXPECT_EQ(s.tentative_deleted, 8u);  // 40 frames / N = 5
}

}  // namespace
}  // namespace mcdt::simtest
