#pragma once
// The search half of active_roi: with no track to follow, one footprint window per
// detector run (geometry/search_windows.hpp), nearest first or nearest the seed first.
//
// A window is held until a new detector output arrives (captured after the last one
// seen), then the next one is chosen from the pose of that moment: the ROI policy may
// run more often than the detector (on a teammate's messages) and the cycle still moves
// one window per detector run. (The detector starts its next frame when its result is
// out, before the ROI that result leads to: each window but the first is looked at once.)
// Until a detector output has been seen (none wired, or none yet) the cycle moves on at
// every call. A new seed (another lost track) restarts the cycle; a seeded cycle keeps to
// the windows within the seed's radius, which the caller grows at walking speed.

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include <mcdt/geometry/search_windows.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/stamp.hpp>

namespace mcdt::nodes {

class SearchCycle {
 public:
  struct Seed {
    std::uint64_t id = 0;  ///< restart the cycle when this changes
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    /// How far the person can be from `position` by now (m): the cycle keeps to the
    /// windows whose ground point is this close (at least the nearest one).
    double radius = 1e9;
  };

  explicit SearchCycle(geometry::SearchWindowOptions options = {},
                       geometry::SearchStart start = geometry::SearchStart::kNearest)
      : options_(options), start_(start) {}

  /// The window to look at now. `used` is the latest detector output (nullptr: none
  /// wired, or none yet) and `used_capture` its capture time. Fails on bad geometry
  /// input; an empty result means no ground in view.
  Result<std::optional<geometry::ImageRect>> next(const geometry::CameraIntrinsics& K,
                                                  const geometry::Pose& pose,
                                                  const geometry::CameraMount& mount,
                                                  const std::optional<Seed>& seed, const Detections* used,
                                                  TimeNs used_capture);
  /// Leave search: the next search starts at its first window.
  void reset();
  std::uint64_t windows_visited() const { return visited_; }

 private:
  /// A detector output not seen before (remembers it).
  bool new_run(const Detections* used, TimeNs used_capture);

  geometry::SearchWindowOptions options_;
  geometry::SearchStart start_ = geometry::SearchStart::kNearest;
  std::optional<geometry::ImageRect> held_;
  bool seen_any_ = false;
  TimeNs last_seen_capture_ = 0;
  std::uint64_t step_ = 0, visited_ = 0;
  std::uint64_t seed_id_ = 0;
};

}  // namespace mcdt::nodes
