#include "robot_model.hpp"

#include <algorithm>
#include <cmath>

namespace mcdt::sim {

namespace {
double wrap_angle(double a) { return std::remainder(a, 2 * M_PI); }
Eigen::Vector3d draw(const Eigen::Vector3d& variance, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = std::sqrt(variance[i]) * n(rng);
  return out;
}
}  // namespace

SimulatedRobot::SimulatedRobot(std::uint32_t id, const geometry::Pose& start, const FlightParams& flight,
                               const SelfPoseErrorParams& error, std::mt19937_64& bias_rng)
    : id_(id), pose_(start), flight_(flight), error_(error) {
  bias_ = draw(error_.bias_initial_variance, bias_rng);
}

void SimulatedRobot::step(double dt, std::mt19937_64& bias_rng) {
  const double a = 1.0 - std::exp(-dt / flight_.velocity_time_constant);
  Eigen::Vector3d target = cmd_.velocity.cwiseMax(-flight_.max_speed).cwiseMin(flight_.max_speed);
  if (!target.allFinite()) target.setZero();
  Eigen::Vector3d change = a * (target - velocity_);
  for (int i = 0; i < 3; ++i)
    if (flight_.max_acceleration[i] > 0.0)
      change[i] = std::clamp(change[i], -flight_.max_acceleration[i] * dt, flight_.max_acceleration[i] * dt);
  velocity_ += change;
  pose_.position += velocity_ * dt;
  double yaw_rate = std::isfinite(cmd_.yaw_rate) ? cmd_.yaw_rate : 0.0;
  yaw_rate = std::clamp(yaw_rate, -flight_.max_yaw_rate, flight_.max_yaw_rate);
  pose_.rpy.z() = wrap_angle(pose_.rpy.z() + yaw_rate * dt);
  bias_ += draw(error_.bias_walk_variance * dt, bias_rng);
}

geometry::PoseWithCovariance SimulatedRobot::reported_pose(std::mt19937_64& noise_rng) const {
  geometry::PoseWithCovariance out;
  out.pose.position = pose_.position + bias_ + draw(error_.position_variance, noise_rng);
  out.pose.rpy = pose_.rpy + draw(error_.attitude_variance, noise_rng);
  out.pose.rpy.z() = wrap_angle(out.pose.rpy.z());
  out.covariance.setZero();
  out.covariance.diagonal().head<3>() = error_.position_variance;
  out.covariance.diagonal().tail<3>() = error_.attitude_variance;
  return out;
}

}  // namespace mcdt::sim
