// Track life in parts: M-of-N confirmer, ground consistency, agreement, the state machine.

#include <cmath>

#include <gtest/gtest.h>

#include "mcdt/estimation/track_lifecycle.hpp"

namespace mcdt::estimation {
namespace {

TEST(MofNConfirmer, ConfirmsOnTheMthHitAndFailsWhenMCannotBeReached) {
  auto c = MofNConfirmer::create(3, 5);
  ASSERT_TRUE(c.ok());
  c->record(true);
  c->record(false);
  c->record(true);
  EXPECT_FALSE(c->satisfied());
  EXPECT_FALSE(c->failed());
  c->record(true);
  EXPECT_TRUE(c->satisfied());
  c->reset();
  for (int i = 0; i < 3; ++i) c->record(i == 0);
  EXPECT_FALSE(c->failed()) << "1 hit in 3 frames: 2 frames left can still make 3";
  c->record(false);
  EXPECT_TRUE(c->failed()) << "1 hit in 4 frames: 1 frame left cannot make 3";
  // Only the first N frames count.
  c->reset();
  for (int i = 0; i < 5; ++i) c->record(false);
  c->record(true);
  c->record(true);
  c->record(true);
  EXPECT_FALSE(c->satisfied());
  EXPECT_TRUE(c->exhausted());
  EXPECT_FALSE(MofNConfirmer::create(0, 5).ok());
  EXPECT_FALSE(MofNConfirmer::create(6, 5).ok());
}

TEST(GroundConsistency, CentroidAtHalfTheHeightIsOnTheGroundAndTwoMetresUpIsNot) {
  GroundConsistency g;
  g.ground_variance = 0.25;
  ASSERT_TRUE(g.validate().ok());
  EXPECT_TRUE(g.consistent(0.845, 0.05));
  EXPECT_TRUE(g.consistent(0.845 + 1.2, 0.05));  // 2.3 sigma: inside the 99 % gate
  EXPECT_FALSE(g.consistent(0.845 + 2.0, 0.05));
  EXPECT_FALSE(g.consistent(0.845 - 2.0, 0.05));
  // The gate is chi-square(1) at 99 %: 2.576 sigma either side.
  const double sigma = std::sqrt(0.05 + 0.25 + 0.0025);
  EXPECT_TRUE(g.consistent(0.845 + 2.57 * sigma, 0.05));
  EXPECT_FALSE(g.consistent(0.845 + 2.59 * sigma, 0.05));
  EXPECT_FALSE(g.consistent(std::nan(""), 0.05));
  EXPECT_FALSE(g.consistent(0.845, 5.0)) << "a height known only to 2.2 m is on no plane";
  g.ground_variance = -1;
  EXPECT_FALSE(g.validate().ok());
}

TEST(TrackAgreement, SameAndDifferentPlaces) {
  TrackAgreement a;
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 0.1;
  EXPECT_TRUE(a.agree({0, 0, 0.85}, P, {0.8, 0.2, 0.85}, P));
  EXPECT_FALSE(a.agree({0, 0, 0.85}, P, {5, 0, 0.85}, P));
}

TEST(TrackLifecycle, TentativeConfirmedLostAndFailed) {
  TrackLifecycleOptions o;  // M = 3, N = 5, T = 2 s
  auto life = TrackLifecycle::create(o);
  ASSERT_TRUE(life.ok());
  EXPECT_EQ(life->status(), TrackStatus::kSearch);
  life->start();
  EXPECT_EQ(life->track_id(), 1u);
  EXPECT_EQ(life->status(), TrackStatus::kTentative);
  life->frame(true);
  EXPECT_FALSE(life->ready());
  life->frame(true);
  ASSERT_TRUE(life->ready());
  life->confirm(false);  // e.g. off the ground: stays tentative
  EXPECT_EQ(life->status(), TrackStatus::kTentative);
  life->frame(true);
  life->confirm(true);
  EXPECT_EQ(life->status(), TrackStatus::kConfirmed);
  EXPECT_FALSE(life->lost(10.0, 8.5));
  EXPECT_TRUE(life->lost(10.0, 7.9));
  life->remove();
  EXPECT_EQ(life->status(), TrackStatus::kSearch);
  life->start();
  for (int i = 0; i < 4; ++i) life->frame(false);
  EXPECT_TRUE(life->failed());
  EXPECT_EQ(life->track_id(), 2u);
  o.lost_after_s = 0;
  EXPECT_FALSE(TrackLifecycle::create(o).ok());
}

}  // namespace
}  // namespace mcdt::estimation
