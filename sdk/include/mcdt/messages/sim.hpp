#pragma once
/// \file
/// Simulation-only messages: what a simulated camera "sees" without rendering pixels,
/// and the ground truth an evaluation compares against.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mcdt/geometry/frames.hpp"
#include "mcdt/geometry/image_types.hpp"
#include "mcdt/message_type.hpp"

namespace mcdt {

/// One simulated camera frame: the person's true box instead of pixels.
struct SimulatedView {
  int image_width = 0;
  int image_height = 0;
  bool person_in_front = false;   ///< the whole person is in front of the camera
  bool person_occluded = false;   ///< hidden from this camera (sim_world's occlusion schedule)
  geometry::BoundingBox person_box;  ///< true box, full-image pixels, NOT clipped to the image
  Eigen::Vector3d person_position = Eigen::Vector3d::Zero();  ///< true centroid, world
  geometry::Pose true_pose;       ///< the robot's true pose when the frame was taken
};

/// The simulator's truth at one instant.
struct GroundTruth {
  Eigen::Vector3d person_position = Eigen::Vector3d::Zero();  ///< centroid, world ENU
  Eigen::Vector3d person_velocity = Eigen::Vector3d::Zero();
  double person_height = 0;
  struct Robot {
    std::uint32_t id = 0;
    geometry::Pose true_pose;
    Eigen::Vector3d position_bias = Eigen::Vector3d::Zero();  ///< reported - true position
  };
  std::vector<Robot> robots;
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::SimulatedView, "mcdt.sim.View", 1);
MCDT_DECLARE_MESSAGE(mcdt::GroundTruth, "mcdt.sim.GroundTruth", 1);
