#pragma once
/// \file
/// ControlCommand and BiasEstimate: outputs of the formation controller and the
/// self-pose bias estimator.

#include <Eigen/Core>

#include "mcdt/message_type.hpp"

namespace mcdt {

/// Velocity command in the world frame plus a yaw-rate (what the flight model follows).
struct ControlCommand {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s, world ENU
  double yaw_rate = 0.0;                               ///< rad/s
};

/// Estimated additive bias of a robot's self-position: true = reported - offset.
struct BiasEstimate {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::ControlCommand, "mcdt.Command", 1);
MCDT_DECLARE_MESSAGE(mcdt::BiasEstimate, "mcdt.Bias", 1);
