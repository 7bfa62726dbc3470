#pragma once
// The reference the formation MPC tracks over its horizon: where the robot should be at
// each step (at `distance` from the predicted person, at `altitude`, on a bearing that the
// spread term turns away from teammates), and how fast that point moves.

#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace mcdt::control {

struct FormationGoal {
  double distance = 8.0;          ///< D_per, m (horizontal)
  double altitude = 8.0;          ///< H_mav, m
  double separation = 0.0;        ///< rad between teammates' bearings; 0: 2 pi / N
  double max_separation = M_PI / 2;  ///< rad, cap of the separation
  double spread_gain = 0.5;       ///< 1/s: bearing correction -> bearing rate
  double max_spread_speed = 1.5;  ///< m/s, tangential speed of the spread (rate = speed / distance)
};

/// The person as the track predicts it: position and velocity at the controller's time.
struct PersonPrediction {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

/// Per axis (rows x, y, z), N steps (columns): reference positions and velocities.
struct HorizonReference {
  Eigen::Matrix3Xd position;
  Eigen::Matrix3Xd velocity;
  double spread_correction = 0.0;  ///< rad this robot's bearing is to turn (diagnostics)
};

/// Reference of a following robot at `self` with teammates at `teammates` (their latest
/// positions), over `steps` of `dt`. The person moves at its predicted velocity; the
/// bearing turns toward the spread target at a bounded rate and stops there.
HorizonReference follow_reference(const FormationGoal& goal, const PersonPrediction& person,
                                  const Eigen::Vector3d& self, const std::vector<Eigen::Vector3d>& teammates,
                                  bool tie_positive, int steps, double dt);

/// Reference of a robot holding `hold` (at rest) over `steps`.
HorizonReference hold_reference(const Eigen::Vector3d& hold, int steps);

/// Yaw rate that turns the camera toward the person: proportional on the yaw error plus
/// the rate at which the bearing to the person turns (the person and the robot moving).
double yaw_rate_toward(const PersonPrediction& person, const Eigen::Vector3d& self, const Eigen::Vector3d& self_velocity,
                       double yaw, double gain, double max_rate);

}  // namespace mcdt::control
