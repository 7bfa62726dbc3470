#include "search_cycle.hpp"


namespace mcdt::nodes {

void SearchCycle::reset() {
  held_.reset();
  step_ = 0;
  seed_id_ = 0;
}

bool SearchCycle::new_run(const Detections* used, TimeNs used_capture) {
  if (used == nullptr || (seen_any_ && used_capture <= last_seen_capture_)) return false;
  seen_any_ = true;
  last_seen_capture_ = used_capture;
  return true;
}

Result<std::optional<geometry::ImageRect>> SearchCycle::next(const geometry::CameraIntrinsics& K,
                                                             const geometry::Pose& pose,
                                                             const geometry::CameraMount& mount,
                                                             const std::optional<Seed>& seed, const Detections* used,
                                                             TimeNs used_capture) {
  const std::uint64_t seed_id = seed ? seed->id : 0;
  if (seed_id != seed_id_) {
    reset();
    seed_id_ = seed_id;
  }
  // Until the detector's output has been seen (not wired, or not yet), every call is
  // taken as a detector run.
  const bool feedback = used != nullptr || seen_any_;
  const bool ran = new_run(used, used_capture);
  if (held_ && (!feedback || ran)) {
    held_.reset();
    ++step_;
    ++visited_;
  }
  if (held_) return held_;
  auto windows = geometry::search_windows(K, pose, mount, options_);
  if (!windows) return windows.status();
  if (windows->empty()) return std::optional<geometry::ImageRect>{};
  const auto order =
      geometry::search_order(*windows, seed ? std::optional<Eigen::Vector3d>(seed->position) : std::nullopt, start_);
  std::size_t reach = order.size();
  if (seed) {
    reach = 1;
    while (reach < order.size() &&
           ((*windows)[order[reach]].ground - seed->position).head<2>().norm() <= seed->radius)
      ++reach;
  }
  held_ = (*windows)[order[step_ % reach]].rect;
  return held_;
}

}  // namespace mcdt::nodes
