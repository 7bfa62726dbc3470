#include "occlusion_schedule.hpp"

#include <cmath>
#include <string>

namespace mcdt::sim {

Result<OcclusionSchedule> OcclusionSchedule::from_triples(const std::vector<double>& v) {
  if (v.size() % 3 != 0) {
    return InvalidArgument("occlusions: expected triples [start_s, end_s, robot_id, ...], got " +
                           std::to_string(v.size()) + " numbers");
  }
  OcclusionSchedule s;
  for (std::size_t i = 0; i < v.size(); i += 3) {
    const double a = v[i], b = v[i + 1], id = v[i + 2];
    const std::string which = "occlusions: triple " + std::to_string(i / 3) + " ";
    if (!std::isfinite(a) || !std::isfinite(b) || !(a >= 0) || !(b > a))
      return InvalidArgument(which + "needs 0 <= start_s < end_s, got [" + std::to_string(a) + ", " +
                             std::to_string(b) + "]");
    if (!(id >= 0) || id != std::floor(id) || id > 4294967295.0)
      return InvalidArgument(which + "needs an integer robot_id >= 0 (0: every robot), got " + std::to_string(id));
    s.intervals_.push_back({a, b, static_cast<std::uint32_t>(id)});
  }
  return s;
}

bool OcclusionSchedule::hidden(double t, std::uint32_t robot_id) const {
  for (const Interval& i : intervals_)
    if (t >= i.start_s && t < i.end_s && (i.robot_id == 0 || i.robot_id == robot_id)) return true;
  return false;
}

}  // namespace mcdt::sim
