#pragma once
// A recorded flight: every robot's true pose over time, as CSV
//   t,robot,x,y,z,roll,pitch,yaw        (s, id, m, rad)
// The paper's offline datasets (No SPBC, No AS-ROI, single-MAV) re-ran its estimation on
// the data of the online flight; replaying a recorded flight does the same here: the
// drones fly exactly as in the online run whatever the ablated estimate says.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <mcdt/geometry/frames.hpp>
#include <mcdt/stamp.hpp>
#include <mcdt/status.hpp>

namespace mcdt::sim {

class FlightLog {
 public:
  /// Reads a CSV written by write(); errors name the file and line.
  static Result<FlightLog> read(const std::string& path);
  /// Writes the header and one row per (time, robot).
  Status write(const std::string& path) const;

  void add(TimeNs t, std::uint32_t robot, const geometry::Pose& pose);
  bool has_robot(std::uint32_t robot) const { return tracks_.count(robot) != 0; }
  /// The pose at time t: interpolated between samples, clamped at the ends.
  geometry::Pose at(std::uint32_t robot, TimeNs t) const;

 private:
  std::map<std::uint32_t, std::vector<std::pair<TimeNs, geometry::Pose>>> tracks_;
};

}  // namespace mcdt::sim
