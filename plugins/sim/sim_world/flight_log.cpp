#include "flight_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace mcdt::sim {

Result<FlightLog> FlightLog::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound(path + ": cannot open the flight log");
  FlightLog log;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1 && line.rfind("t,", 0) == 0) continue;  // header
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    double t, robot, v[6];
    if (!(row >> t >> robot >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5]))
      return InvalidArgument(path + ":" + std::to_string(n) + ": expected 8 numbers t,robot,x,y,z,roll,pitch,yaw");
    for (double x : v)
      if (!std::isfinite(x)) return InvalidArgument(path + ":" + std::to_string(n) + ": a value is not finite");
    if (!(robot >= 0 && robot == std::floor(robot)))
      return InvalidArgument(path + ":" + std::to_string(n) + ": robot id must be a non-negative integer");
    geometry::Pose p;
    p.position = {v[0], v[1], v[2]};
    p.rpy = {v[3], v[4], v[5]};
    auto& track = log.tracks_[static_cast<std::uint32_t>(robot)];
    const TimeNs tn = from_seconds(t);
    if (!track.empty() && tn <= track.back().first)
      return InvalidArgument(path + ":" + std::to_string(n) + ": times of a robot must increase");
    track.emplace_back(tn, p);
  }
  if (log.tracks_.empty()) return InvalidArgument(path + ": the flight log has no rows");
  return log;
}

Status FlightLog::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) return Unavailable(path + ": cannot write the flight log");
  out << "t,robot,x,y,z,roll,pitch,yaw\n";
  char buf[256];
  for (const auto& [robot, track] : tracks_)
    for (const auto& [t, p] : track) {
      std::snprintf(buf, sizeof buf, "%.9f,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", seconds(t), robot,
                    p.position.x(), p.position.y(), p.position.z(), p.rpy.x(), p.rpy.y(), p.rpy.z());
      out << buf;
    }
  return out ? OkStatus() : Unavailable(path + ": write failed");
}

void FlightLog::add(TimeNs t, std::uint32_t robot, const geometry::Pose& pose) {
  tracks_[robot].emplace_back(t, pose);
}

geometry::Pose FlightLog::at(std::uint32_t robot, TimeNs t) const {
  const auto& track = tracks_.at(robot);
  if (t <= track.front().first) return track.front().second;
  if (t >= track.back().first) return track.back().second;
  auto hi = std::lower_bound(track.begin(), track.end(), t, [](const auto& s, TimeNs v) { return s.first < v; });
  if (hi->first == t) return hi->second;
  auto lo = std::prev(hi);
  const double w = double(t - lo->first) / double(hi->first - lo->first);
  geometry::Pose p;
  p.position = (1 - w) * lo->second.position + w * hi->second.position;
  for (int i = 0; i < 3; ++i)
    p.rpy[i] = std::remainder(lo->second.rpy[i] + w * std::remainder(hi->second.rpy[i] - lo->second.rpy[i], 2 * M_PI),
                              2 * M_PI);
  return p;
}

}  // namespace mcdt::sim
