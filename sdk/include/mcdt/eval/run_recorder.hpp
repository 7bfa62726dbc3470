#pragma once
/// \file
/// RunRecorder: what a simulated fleet run did, for its scores and its maps. Subscribed to
/// an engine before it runs, it keeps the simulator's truth (the person, every robot's
/// true pose), each named robot's initialized track estimates with their covariance and
/// its detector attempts. `mcdt eval` scores from it (experiment.hpp) and `mcdt run
/// --report` and the evaluation report draw its trace (map_plot.hpp).
///
/// \code
///   mcdt::eval::RunRecorder rec;
///   if (auto st = rec.attach(engine, {"mav1", "mav2"}, {}); !st.ok()) return st;
///   engine.run();
///   mcdt::eval::RunTrace trace = rec.trace(0);        // robot mav1's estimate
/// \endcode

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mcdt/stamp.hpp"
#include "mcdt/status.hpp"

namespace mcdt {
class Engine;
}

namespace mcdt::eval {

/// The ports a recorder listens to (robot ports are "<robot>/<port>").
struct RecorderPorts {
  std::string truth = "world/sim.truth";
  std::string track = "tracker.track";
  std::string detections = "detector.detections";
};

/// One robot's true path.
struct RobotPath {
  std::uint32_t id = 0;
  std::vector<double> time;
  std::vector<Eigen::Vector3d> position;
  std::vector<double> yaw;  ///< rad, 0 = east
};

/// One run drawn from above: the truth and one robot's fused estimate.
struct RunTrace {
  std::vector<double> truth_time;
  std::vector<Eigen::Vector3d> truth;  ///< the person's true centroid
  std::vector<RobotPath> robots;       ///< true poses, by id
  std::string estimate_robot;          ///< whose estimate
  std::vector<double> estimate_time;
  std::vector<Eigen::Vector3d> estimate;
  std::vector<Eigen::Matrix3d> estimate_covariance;
  /// The paper's reference: the fitted square's outline, or the mean point (side 0).
  Eigen::Vector2d reference_center = Eigen::Vector2d::Zero();
  double reference_z = 0, reference_side = 0;
};

class RunRecorder {
 public:
  struct Estimate {
    double time = 0;
    int robot = 0;  ///< index into the robots given to attach()
    Eigen::Vector3d position;
    Eigen::Matrix3d covariance;
  };

  /// Subscribes; an error when a port does not exist (names it).
  Status attach(Engine& engine, const std::vector<std::string>& robots, const RecorderPorts& ports);

  const std::vector<Estimate>& estimates() const { return estimates_; }
  /// The truth nearest time t; nullopt before any.
  std::optional<Eigen::Vector3d> truth_at(TimeNs t) const;
  std::uint64_t attempts(int robot) const { return attempts_[robot]; }
  std::uint64_t positives(int robot) const { return positives_[robot]; }
  /// The trace with robot `robot`'s estimate; the reference is left for the caller.
  RunTrace trace(int robot) const;

 private:
  std::vector<std::string> robots_;
  std::vector<std::uint64_t> attempts_, positives_;
  std::vector<Estimate> estimates_;
  std::vector<std::pair<TimeNs, Eigen::Vector3d>> truth_;
  std::vector<RobotPath> paths_;
};

/// Robot names of a fleet spec's nodes ("mav1/detector" -> "mav1"), in id order.
std::vector<std::string> robot_names(const Engine& engine);

}  // namespace mcdt::eval
