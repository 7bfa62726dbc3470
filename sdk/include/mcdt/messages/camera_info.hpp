#pragma once
/// \file
/// CameraInfo: intrinsics, distortion and the camera's mount on the robot body.

#include <array>
#include <string>

#include <Eigen/Core>

#include "mcdt/message_type.hpp"

namespace mcdt {

struct CameraInfo {
  std::string camera_id;
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};  ///< OpenCV order: k1, k2, p1, p2, k3
  /// Camera mount: optical frame relative to the body frame (FLU).
  Eigen::Vector3d mount_translation = Eigen::Vector3d::Zero();  ///< metres, in body frame
  Eigen::Vector3d mount_rpy = Eigen::Vector3d::Zero();          ///< radians, body -> camera (FLU camera axes)
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::CameraInfo, "mcdt.CameraInfo", 1);
