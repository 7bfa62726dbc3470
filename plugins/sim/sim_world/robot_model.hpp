#pragma once
// A simulated drone: a first-order velocity response to the controller's command (with
// optional acceleration limits), and the
// self-localisation error it reports (a time-varying position bias plus white noise drawn
// from the covariance it reports).

#include <random>

#include <Eigen/Core>

#include <mcdt/geometry/frames.hpp>
#include <mcdt/messages/command.hpp>

namespace mcdt::sim {

struct FlightParams {
  double velocity_time_constant = 0.5;  ///< s, first-order lag of the velocity loop
  double max_speed = 3.0;               ///< m/s, horizontal and vertical each
  double max_yaw_rate = 1.0;            ///< rad/s
  /// m/s^2 per axis; 0: unlimited (the default, a pure first-order lag). A plant the
  /// formation MPC does not model: its own bounds are higher, its model has no lag.
  Eigen::Vector3d max_acceleration = Eigen::Vector3d::Zero();
};

struct SelfPoseErrorParams {
  Eigen::Vector3d bias_initial_variance{0.5, 0.5, 1.0};  ///< m^2 (reference GPS drift)
  Eigen::Vector3d bias_walk_variance{0.002, 0.002, 0.002};  ///< m^2 per second
  Eigen::Vector3d position_variance{0.06, 0.06, 0.01};      ///< m^2, reported and drawn
  Eigen::Vector3d attitude_variance{1e-4, 1e-4, 1e-4};      ///< rad^2, reported and drawn
};

class SimulatedRobot {
 public:
  SimulatedRobot(std::uint32_t id, const geometry::Pose& start, const FlightParams& flight,
                 const SelfPoseErrorParams& error, std::mt19937_64& bias_rng);

  void command(const ControlCommand& c) { cmd_ = c; }
  /// Replaces the flown pose (a replayed flight); the bias keeps its own course.
  void set_pose(const geometry::Pose& p) { pose_ = p; }
  /// Advances the flight and the bias random walk by dt.
  void step(double dt, std::mt19937_64& bias_rng);
  /// The self-pose the robot believes, with the covariance it reports.
  geometry::PoseWithCovariance reported_pose(std::mt19937_64& noise_rng) const;

  std::uint32_t id() const { return id_; }
  const geometry::Pose& true_pose() const { return pose_; }
  const Eigen::Vector3d& bias() const { return bias_; }

 private:
  std::uint32_t id_;
  geometry::Pose pose_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  ControlCommand cmd_;
  FlightParams flight_;
  SelfPoseErrorParams error_;
};

}  // namespace mcdt::sim
