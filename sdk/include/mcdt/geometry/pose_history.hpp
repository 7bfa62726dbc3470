#pragma once
/// \file
/// PoseHistory: a short, time-ordered buffer of self-poses, so data captured in the past
/// (a detection published 257 ms after its frame) is projected with the pose the robot
/// had at capture time, not the newest one. The idea of a tf buffer, for one frame pair.
///
/// Position and attitude are interpolated linearly between the two poses around the
/// requested time (angles along the shorter way); the covariance is the larger, entry by
/// entry, of the two neighbours' (never optimistic). Outside the buffered span the
/// nearest pose is used if it is within `max_extrapolation`, otherwise nothing.
///
/// \code
///   PoseHistory h(from_seconds(2.0));        // keep 2 s
///   h.add(stamp.capture_time, pose);          // on every pose
///   auto p = h.at(detection_stamp.capture_time, from_millis(100));
///   if (!p) reject("no pose near the capture time");
/// \endcode

#include <deque>
#include <optional>

#include "mcdt/geometry/frames.hpp"
#include "mcdt/stamp.hpp"

namespace mcdt::geometry {

class PoseHistory {
 public:
  /// Keeps poses no older than `span` behind the newest one.
  explicit PoseHistory(TimeNs span = 2 * kNsPerSecond) : span_(span) {}

  /// Adds a pose; one older than the newest is inserted in order, an exact duplicate
  /// (same time) replaces the stored one.
  void add(TimeNs t, const PoseWithCovariance& pose);

  /// The pose at time t (see the file comment), or nullopt when the buffer is empty or
  /// t lies more than `max_extrapolation` outside the buffered span.
  std::optional<PoseWithCovariance> at(TimeNs t, TimeNs max_extrapolation) const;

  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  TimeNs newest_time() const { return poses_.empty() ? 0 : poses_.back().first; }

 private:
  TimeNs span_;
  std::deque<std::pair<TimeNs, PoseWithCovariance>> poses_;
};

}  // namespace mcdt::geometry
