#pragma once
// When the person is hidden from a camera: intervals [start, end) of simulated time, each
// for one robot id or for all (robot 0). Given in YAML as a flat list of triples
// [start_s, end_s, robot_id, ...] (sim_world's `occlusions` parameter).

#include <cstdint>
#include <vector>

#include <mcdt/status.hpp>

namespace mcdt::sim {

class OcclusionSchedule {
 public:
  struct Interval {
    double start_s = 0, end_s = 0;
    std::uint32_t robot_id = 0;  ///< 0: every robot
  };

  /// Fails (with the triple's index) unless the list is triples of finite
  /// 0 <= start < end and an integer robot id >= 0.
  static Result<OcclusionSchedule> from_triples(const std::vector<double>& values);

  /// The person is hidden from robot `robot_id` at time t (seconds since the start).
  bool hidden(double t, std::uint32_t robot_id) const;
  const std::vector<Interval>& intervals() const { return intervals_; }

 private:
  std::vector<Interval> intervals_;
};

}  // namespace mcdt::sim
