#pragma once
/// \file
/// A robot's track life over a run, from its Track stream and the truth: how soon it
/// found the person, how often it confirmed and lost a track, how long it searched, and
/// how many confirmed tracks were false (track_score and the evaluation both use it).
///
/// \code
///   TrackEventOptions o;
///   o.reacquire_after_s = 45.0;                 // an occlusion ended at 45 s
///   TrackEventCounter counter(o);
///   for each track message: counter.add(track, truth_at(track.time));
///   TrackEvents e = counter.events();
/// \endcode

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "mcdt/messages/track.hpp"

namespace mcdt::eval {

struct TrackEventOptions {
  /// A confirmed track whose median 3D error over its confirmed life is above this is
  /// false, m. (Its error at the moment of confirmation would also count a true track
  /// seen with an uncorrected self-pose bias of a metre or two.)
  double false_track_distance = 2.0;
  /// When set (an occlusion's end, s): the time from it to the first confirmed track
  /// updated with a measurement captured at or after it.
  std::optional<double> reacquire_after_s;
};

struct TrackEvents {
  std::optional<double> first_confirmed_s;  ///< time of the first confirmed track, s since 0
  std::uint64_t confirmations = 0;          ///< tracks that became confirmed
  std::uint64_t deletions = 0;              ///< confirmed tracks that ended (lost, restarted)
  std::uint64_t false_tracks = 0;           ///< confirmed tracks farther than false_track_distance
  double search_s = 0;                      ///< time without a confirmed or tentative track
  double tentative_s = 0;                   ///< time with a tentative track only
  std::optional<double> reacquired_s;       ///< see TrackEventOptions::reacquire_after_s
};

class TrackEventCounter {
 public:
  explicit TrackEventCounter(TrackEventOptions options = {}) : options_(options) {}

  /// One track message, in publication order; `truth` is the person's centroid at
  /// track.time when known (a track with no truth samples is not judged false).
  void add(const Track& track, const std::optional<Eigen::Vector3d>& truth);
  /// The events so far (the current confirmed track judged on its life so far).
  TrackEvents events() const;

 private:
  TrackEventOptions options_;
  TrackEvents events_;
  bool have_previous_ = false;
  double previous_time_ = 0;
  TrackStatus previous_status_ = TrackStatus::kSearch;
  std::uint64_t previous_id_ = 0;
  std::vector<double> life_errors_;  ///< the current confirmed track's errors
  bool any_confirmed_ = false;
  std::uint64_t confirmed_id_ = 0;  ///< the last track id counted as a confirmation
};

}  // namespace mcdt::eval
