#pragma once
/// \file
/// Geometry of a team flying around one person: the saturated teammate repulsion (the
/// reference's potential-field layer on top of its MPC) and the decentralised spread of
/// bearings that keeps the cameras' viewing directions apart (triangulation).
///
/// Bearings are angles of robot - person in the horizontal plane (rad, 0 = east).

#include <vector>

#include <Eigen/Core>

namespace mcdt::control {

struct RepulsionParams {
  double radius = 4.0;  ///< m: teammates closer than this repel
  double gain = 1.0;    ///< (m/s) per metre of intrusion
  double max = 1.5;     ///< m/s: saturation of the summed repulsion
};

/// sum over teammates closer than `radius` of gain * (radius - d) * (self - mate) / d,
/// saturated in norm at `max`. Teammates at the same point (d < 1e-6) contribute nothing
/// (no direction); non-finite positions are skipped.
Eigen::Vector3d teammate_repulsion(const Eigen::Vector3d& self, const std::vector<Eigen::Vector3d>& teammates,
                                   const RepulsionParams& params);

/// The target angular separation of consecutive robots for a team of `team_size`:
/// `separation` (rad) when > 0, else 2 pi / team_size; capped at `cap` (rad) either way
/// (two cameras triangulate best near 90 degrees apart, not facing each other at 180).
double spread_target_separation(int team_size, double separation, double cap);

/// How far (rad, signed) this robot's bearing should turn so that no teammate is closer
/// than `separation` in bearing: the sum over teammates within `separation` of half the
/// gap (separation - |delta|), away from each. Every robot applies it to itself and so
/// covers its half of each gap; two robots end exactly `separation` apart. A teammate at
/// the same bearing is passed on the side `tie_positive` picks (e.g. by robot id), so
/// two robots never pick the same side.
double spread_bearing_correction(double self_bearing, const std::vector<double>& teammate_bearings,
                                 double separation, bool tie_positive);

/// a - b wrapped to (-pi, pi].
double bearing_difference(double a, double b);

}  // namespace mcdt::control
