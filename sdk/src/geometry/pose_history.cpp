#include "mcdt/geometry/pose_history.hpp"

#include <algorithm>
#include <cmath>

namespace mcdt::geometry {

void PoseHistory::add(TimeNs t, const PoseWithCovariance& pose) {
  auto it = std::lower_bound(poses_.begin(), poses_.end(), t, [](const auto& p, TimeNs v) { return p.first < v; });
  if (it != poses_.end() && it->first == t)
    it->second = pose;
  else
    poses_.insert(it, {t, pose});
  while (!poses_.empty() && poses_.back().first - poses_.front().first > span_) poses_.pop_front();
}

std::optional<PoseWithCovariance> PoseHistory::at(TimeNs t, TimeNs max_extrapolation) const {
  if (poses_.empty()) return std::nullopt;
  if (t <= poses_.front().first) {
    if (poses_.front().first - t > max_extrapolation) return std::nullopt;
    return poses_.front().second;
  }
  if (t >= poses_.back().first) {
    if (t - poses_.back().first > max_extrapolation) return std::nullopt;
    return poses_.back().second;
  }
  auto hi = std::lower_bound(poses_.begin(), poses_.end(), t, [](const auto& p, TimeNs v) { return p.first < v; });
  if (hi->first == t) return hi->second;
  auto lo = std::prev(hi);
  const double w = double(t - lo->first) / double(hi->first - lo->first);
  const PoseWithCovariance& a = lo->second;
  const PoseWithCovariance& b = hi->second;
  PoseWithCovariance out;
  out.pose.position = (1 - w) * a.pose.position + w * b.pose.position;
  for (int i = 0; i < 3; ++i) {
    const double d = std::remainder(b.pose.rpy[i] - a.pose.rpy[i], 2 * M_PI);
    out.pose.rpy[i] = std::remainder(a.pose.rpy[i] + w * d, 2 * M_PI);
  }
  out.covariance = a.covariance.cwiseMax(b.covariance);
  return out;
}

}  // namespace mcdt::geometry
