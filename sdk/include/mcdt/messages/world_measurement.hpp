#pragma once
/// \file
/// WorldMeasurements: detections turned into 3D world points with covariance, as shared
/// between robots (Algorithm 1, steps 2-3). Only these compact measurements travel.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mcdt/message_type.hpp"
#include "mcdt/messages/pose.hpp"

namespace mcdt {

struct WorldMeasurement {
  Eigen::Vector3d z = Eigen::Vector3d::Zero();  ///< person centroid, world ENU (m)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< Q (m^2)
  float score = 0.f;
};

/// All person measurements of one frame of one robot (several boxes -> several entries;
/// the tracker picks among them). Empty when the detector ran and found nobody.
struct WorldMeasurements {
  std::uint32_t robot_id = 0;
  PoseWithCovariance robot_pose;  ///< the self-pose used for the projection
  std::vector<WorldMeasurement> measurements;
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::WorldMeasurements, "mcdt.WorldMeasurements", 1);
