#pragma once
/// \file
/// WorldMeasurements: detections turned into 3D world points with covariance, as shared
/// between robots (Algorithm 1, steps 2-3). Only these compact measurements travel.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "mcdt/geometry/box_observation.hpp"
#include "mcdt/message_type.hpp"
#include "mcdt/messages/pose.hpp"

namespace mcdt {

struct WorldMeasurement {
  Eigen::Vector3d z = Eigen::Vector3d::Zero();  ///< person centroid, world ENU (m)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< Q (m^2)
  float score = 0.f;
  /// The box z came from, with the camera, pose and height prior that interpret it, so a
  /// tracker can update in image space (geometry/box_observation.hpp). box_to_world fills
  /// it unless told not to (attach_box: false); empty for measurements of other origins.
  std::optional<geometry::BoxObservation> box;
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
