#pragma once
/// \file
/// Track: the fused estimate of the person, position and velocity with covariance.

#include <Eigen/Core>

#include "mcdt/message_type.hpp"
#include "mcdt/stamp.hpp"

namespace mcdt {

struct Track {
  bool initialized = false;
  TimeNs time = 0;  ///< the time the state refers to
  Eigen::Matrix<double, 6, 1> state = Eigen::Matrix<double, 6, 1>::Zero();      ///< [p; v], world ENU
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  TimeNs last_update = 0;  ///< capture time of the last fused measurement
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::Track, "mcdt.Track", 1);
