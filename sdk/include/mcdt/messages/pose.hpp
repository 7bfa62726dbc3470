#pragma once
/// \file
/// PoseWithCovariance: a robot's 6D self-pose in the world frame (ENU) with 6x6 covariance.

#include <Eigen/Core>

#include "mcdt/message_type.hpp"

namespace mcdt {

struct PoseWithCovariance {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< metres, world ENU
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       ///< roll, pitch, yaw (rad), body FLU, ZYX order
  /// Covariance of [x y z roll pitch yaw] (m^2, rad^2).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::PoseWithCovariance, "mcdt.Pose", 1);
