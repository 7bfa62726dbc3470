#pragma once
/// \file
/// CameraInfo: intrinsics, distortion and the camera's mount on the robot body, with the
/// conventions of mcdt/geometry/frames.hpp.

#include <string>

#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/geometry/frames.hpp"
#include "mcdt/message_type.hpp"

namespace mcdt {

struct CameraInfo {
  std::string camera_id;
  geometry::CameraIntrinsics intrinsics;
  geometry::CameraMount mount;
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::CameraInfo, "mcdt.CameraInfo", 1);
