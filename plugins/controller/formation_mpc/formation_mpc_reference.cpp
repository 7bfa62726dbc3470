#include "formation_mpc_reference.hpp"

#include <algorithm>
#include <cmath>

#include <mcdt/control/formation_geometry.hpp>

namespace mcdt::control {

namespace {
double bearing_of(const Eigen::Vector3d& p, const Eigen::Vector3d& person) {
  return std::atan2(p.y() - person.y(), p.x() - person.x());
}
}  // namespace

HorizonReference follow_reference(const FormationGoal& goal, const PersonPrediction& person,
                                  const Eigen::Vector3d& self, const std::vector<Eigen::Vector3d>& teammates,
                                  bool tie_positive, int steps, double dt) {
  const Eigen::Vector2d away = (self - person.position).head<2>();
  // Straight above the person there is no bearing: take east, the spread sorts it out.
  const double bearing = away.norm() > 1e-6 ? bearing_of(self, person.position) : 0.0;
  std::vector<double> mates;
  mates.reserve(teammates.size());
  for (const auto& m : teammates) mates.push_back(bearing_of(m, person.position));
  const int team = static_cast<int>(teammates.size()) + 1;
  const double separation = spread_target_separation(team, goal.separation, goal.max_separation);
  const double correction = spread_bearing_correction(bearing, mates, separation, tie_positive);
  const double max_rate = goal.max_spread_speed / goal.distance;
  const double rate = std::copysign(std::min(goal.spread_gain * std::abs(correction), max_rate), correction);

  HorizonReference ref;
  ref.position.resize(3, steps);
  ref.velocity.resize(3, steps);
  ref.spread_correction = correction;
  for (int k = 0; k < steps; ++k) {
    const double t = dt * (k + 1);
    const bool turning = std::abs(rate * t) < std::abs(correction);
    const double theta = bearing + (turning ? rate * t : correction);
    const Eigen::Vector2d radial(std::cos(theta), std::sin(theta));
    const Eigen::Vector2d tangential(-radial.y(), radial.x());
    const Eigen::Vector3d p = person.position + t * person.velocity;
    ref.position.col(k) << p.x() + goal.distance * radial.x(), p.y() + goal.distance * radial.y(), goal.altitude;
    const Eigen::Vector2d v = person.velocity.head<2>() + (turning ? goal.distance * rate : 0.0) * tangential;
    ref.velocity.col(k) << v.x(), v.y(), 0.0;
  }
  return ref;
}

HorizonReference hold_reference(const Eigen::Vector3d& hold, int steps) {
  HorizonReference ref;
  ref.position = hold.replicate(1, steps);
  ref.velocity = Eigen::Matrix3Xd::Zero(3, steps);
  return ref;
}

double yaw_rate_toward(const PersonPrediction& person, const Eigen::Vector3d& self, const Eigen::Vector3d& self_velocity,
                       double yaw, double gain, double max_rate) {
  const Eigen::Vector2d rel = (person.position - self).head<2>();
  const double r2 = rel.squaredNorm();
  if (r2 < 1e-12) return 0.0;
  const double wanted = std::atan2(rel.y(), rel.x());
  const Eigen::Vector2d rel_velocity = (person.velocity - self_velocity).head<2>();
  const double bearing_rate = (rel.x() * rel_velocity.y() - rel.y() * rel_velocity.x()) / r2;
  return std::clamp(gain * bearing_difference(wanted, yaw) + bearing_rate, -max_rate, max_rate);
}

}  // namespace mcdt::control
