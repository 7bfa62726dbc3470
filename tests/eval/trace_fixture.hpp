#pragma once
// A synthetic run seen from above: the person walks a 3 m square for 40 s, two drones
// stand 8 m east and 8 m north of its start, the estimate is the truth with a fixed
// covariance (sd 0.2 m east, 0.1 m north).
#include <cmath>

#include <mcdt/eval/run_recorder.hpp>

namespace mcdt::eval::fixture {

inline RunTrace square_walk_trace() {
  RunTrace t;
  t.robots = {{1, {}, {}, {}}, {2, {}, {}, {}}};
  for (int i = 0; i <= 400; ++i) {
    const double time = 0.1 * i, s = std::fmod(time * 0.3, 12.0);  // 0.3 m/s along the 12 m outline
    Eigen::Vector3d p(s < 3 ? s : s < 6 ? 3 : s < 9 ? 9 - s : 0, s < 3 ? 0 : s < 6 ? s - 3 : s < 9 ? 3 : 12 - s, 0.85);
    t.truth_time.push_back(time);
    t.truth.push_back(p);
    t.robots[0].time.push_back(time), t.robots[0].position.push_back({8, 0, 8}), t.robots[0].yaw.push_back(M_PI);
    t.robots[1].time.push_back(time), t.robots[1].position.push_back({0, 8, 8}), t.robots[1].yaw.push_back(-M_PI / 2);
    t.estimate_time.push_back(time);
    t.estimate.push_back(p);
    t.estimate_covariance.push_back(Eigen::Vector3d(0.04, 0.01, 0.01).asDiagonal());
  }
  t.estimate_robot = "mav1";
  t.reference_center = {1.5, 1.5};
  t.reference_z = 0.85;
  t.reference_side = 3.0;
  return t;
}

}  // namespace mcdt::eval::fixture
