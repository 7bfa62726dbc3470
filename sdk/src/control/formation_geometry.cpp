#include "mcdt/control/formation_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace mcdt::control {

Eigen::Vector3d teammate_repulsion(const Eigen::Vector3d& self, const std::vector<Eigen::Vector3d>& teammates,
                                   const RepulsionParams& params) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& mate : teammates) {
    if (!mate.allFinite()) continue;
    const Eigen::Vector3d away = self - mate;
    const double d = away.norm();
    if (d < params.radius && d > 1e-6) sum += params.gain * (params.radius - d) * away / d;
  }
  const double norm = sum.norm();
  return norm > params.max ? Eigen::Vector3d(sum * (params.max / norm)) : sum;
}

double spread_target_separation(int team_size, double separation, double cap) {
  const double even = team_size > 0 ? 2.0 * M_PI / team_size : 2.0 * M_PI;
  return std::min(separation > 0.0 ? separation : even, cap);
}

double bearing_difference(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * M_PI);
  return d == -M_PI ? M_PI : d;
}

double spread_bearing_correction(double self_bearing, const std::vector<double>& teammate_bearings,
                                 double separation, bool tie_positive) {
  double correction = 0.0;
  for (double mate : teammate_bearings) {
    if (!std::isfinite(mate)) continue;
    const double delta = bearing_difference(self_bearing, mate);
    const double gap = separation - std::abs(delta);
    if (gap <= 0.0) continue;
    const double side = std::abs(delta) > 1e-9 ? (delta > 0 ? 1.0 : -1.0) : (tie_positive ? 1.0 : -1.0);
    correction += side * gap;
  }
  // Each robot covers half of every gap: its teammate turns the other way by as much.
  return 0.5 * correction;
}

}  // namespace mcdt::control
