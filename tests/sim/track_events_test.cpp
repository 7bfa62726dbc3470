// The track-life counter shared by track_score and mcdt eval: first confirmation,
// confirmations, deletions, time in search, false tracks, re-acquisition.
#include <gtest/gtest.h>

#include <mcdt/eval/track_events.hpp>

namespace {

using mcdt::Track;
using mcdt::TrackStatus;

Track track(double t, TrackStatus status, std::uint64_t id, double x, double last_update) {
  Track tr;
  tr.status = status;
  tr.initialized = status == TrackStatus::kConfirmed;
  tr.track_id = id;
  tr.has_estimate = status != TrackStatus::kSearch;
  tr.time = mcdt::from_seconds(t);
  tr.last_update = mcdt::from_seconds(last_update);
  tr.state << x, 0, 0.85, 0, 0, 0;
  return tr;
}

TEST(TrackEvents, CountsALifeOfSearchConfirmationLossAndAFalseTrack) {
  mcdt::eval::TrackEventOptions o;
  o.reacquire_after_s = 10.0;
  mcdt::eval::TrackEventCounter c(o);
  const Eigen::Vector3d person(0, 0, 0.85);
  double t = 0;
  // 1 s of search, 0.5 s tentative, confirmed on the person until 6 s, lost.
  for (; t < 1.0; t += 0.25) c.add(track(t, TrackStatus::kSearch, 0, 0, 0), person);
  for (; t < 1.5; t += 0.25) c.add(track(t, TrackStatus::kTentative, 1, 0.3, t), person);
  for (; t < 6.0; t += 0.25) c.add(track(t, TrackStatus::kConfirmed, 1, 0.3, t), person);
  // Search, then a ghost 5 m away confirmed (a false track), deleted at 9 s.
  for (; t < 7.0; t += 0.25) c.add(track(t, TrackStatus::kSearch, 1, 0.3, 5.75), person);
  for (; t < 9.0; t += 0.25) c.add(track(t, TrackStatus::kConfirmed, 2, 5.0, t), person);
  // The person again after 10 s: confirmed with an update captured at 10.5 s.
  for (; t < 10.5; t += 0.25) c.add(track(t, TrackStatus::kSearch, 2, 5.0, 8.75), person);
  for (; t < 12.0; t += 0.25) c.add(track(t, TrackStatus::kConfirmed, 3, 0.2, t), person);
  const mcdt::eval::TrackEvents e = c.events();
  ASSERT_TRUE(e.first_confirmed_s.has_value());
  EXPECT_DOUBLE_EQ(*e.first_confirmed_s, 1.5);
  EXPECT_EQ(e.confirmations, 3u);
  EXPECT_EQ(e.deletions, 2u);
  EXPECT_EQ(e.false_tracks, 1u) << "only the ghost's median error is above 2 m";
  EXPECT_DOUBLE_EQ(e.search_s, 1.0 + 1.0 + 1.5);
  EXPECT_DOUBLE_EQ(e.tentative_s, 0.5);
  ASSERT_TRUE(e.reacquired_s.has_value());
  EXPECT_DOUBLE_EQ(*e.reacquired_s, 0.5);
}

TEST(TrackEvents, NeverConfirmedAndAnOldStyleTrackerThatOnlySaysInitialized) {
  mcdt::eval::TrackEventCounter never;
  for (int k = 0; k < 10; ++k) never.add(track(0.25 * k, TrackStatus::kSearch, 0, 0, 0), std::nullopt);
  EXPECT_FALSE(never.events().first_confirmed_s.has_value());
  EXPECT_EQ(never.events().confirmations, 0u);
  mcdt::eval::TrackEventCounter old;
  Track t = track(1.0, TrackStatus::kSearch, 0, 0, 1.0);
  t.initialized = true;
  old.add(t, std::nullopt);
  EXPECT_EQ(old.events().confirmations, 1u);
  EXPECT_EQ(old.events().false_tracks, 0u) << "no truth: not judged";
}

}  // namespace
