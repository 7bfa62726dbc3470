#pragma once
/// \file
/// PoseWithCovariance: a robot's 6D self-pose in the world frame (ENU) with its 6x6
/// covariance over [x, y, z, roll, pitch, yaw]; see mcdt/geometry/frames.hpp.

#include "mcdt/geometry/frames.hpp"
#include "mcdt/message_type.hpp"

namespace mcdt {

using PoseWithCovariance = geometry::PoseWithCovariance;

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::geometry::PoseWithCovariance, "mcdt.Pose", 1);
