#pragma once
// Test support: formation_mpc in closed loop with sim_world's flight model and person
// motion. Every robot's controller (a NodeRunner) gets the robot's reported self-pose,
// its teammates' reported poses (one run each, as a queue port delivers them) and a
// fused track = the true person + Gaussian error at the tracker's rate; the simulated
// drones fly its commands. Measured on the true poses: inter-robot distances, whether
// the person is inside each camera's image, the commands' bounds, the final formation.

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <mcdt/control/formation_geometry.hpp>
#include <mcdt/geometry/camera_intrinsics.hpp>
#include <mcdt/geometry/pinhole.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "formation_mpc_node.hpp"
#include "person_motion.hpp"
#include "robot_model.hpp"

namespace mcdt::control::loop {

struct Config {
  int robots = 2;
  sim::PersonMotionParams person{"random_walk", {0.0, 0.0}, 1.6, 3.0, 2.0};
  double duration = 30.0;                  ///< s
  std::vector<geometry::Pose> starts;      ///< empty: the sim's default circle (8 m, 90 deg apart)
  std::map<std::string, ParamValue> params;  ///< formation_mpc parameters
  /// The plant: sim_world's velocity loop (tau 0.5 s, 3 m/s) plus acceleration limits
  /// below the MPC's bounds (5/5/2): neither the lag nor these are in the MPC's model.
  sim::FlightParams flight{0.5, 3.0, 1.0, Eigen::Vector3d(4.0, 4.0, 1.5)};
  double track_position_std = 0.15;        ///< m per axis: the fused estimate's error
  double track_velocity_std = 0.2;         ///< m/s per axis
  double control_period = 0.125;           ///< s: the track's rate (two drones' detections, ~8 Hz)
  std::uint64_t seed = 1;
};

struct Result {
  double min_distance = 1e9;         ///< m, between any two robots over the run (true poses)
  long frames = 0, frames_in_view = 0;  ///< robot-ticks; person's head, centre and feet in the image
  bool commands_in_bounds = true;
  long commands = 0;
  std::vector<double> separation;    ///< deg, per tick: smallest bearing gap between two robots
  std::vector<double> distance_error, altitude_error, yaw_error;  ///< per robot, mean of the last 2 s
  FormationMpcCounters counters;     ///< summed over the robots
};

inline geometry::Pose pose_on_circle(double bearing, double dist, double alt, const Eigen::Vector2d& c = {0, 0}) {
  geometry::Pose p;
  p.position = Eigen::Vector3d(c.x() + dist * std::cos(bearing), c.y() + dist * std::sin(bearing), alt);
  p.rpy = Eigen::Vector3d(0, 0, std::remainder(bearing + M_PI, 2 * M_PI));
  return p;
}

inline bool person_in_view(const geometry::Pose& pose, const Eigen::Vector3d& centre, double height) {
  static const geometry::CameraIntrinsics k = geometry::CameraIntrinsics::reference_simulated();
  static const geometry::CameraMount mount = geometry::CameraMount::reference();
  for (double dz : {-0.5 * height, 0.0, 0.5 * height}) {
    auto px = geometry::project_world_point(k, pose, mount, centre + Eigen::Vector3d(0, 0, dz));
    if (!px || px->pixel.x() < 0 || px->pixel.x() > k.width || px->pixel.y() < 0 || px->pixel.y() > k.height)
      return false;
  }
  return true;
}

inline double min_bearing_gap_deg(const std::vector<sim::SimulatedRobot>& robots, const Eigen::Vector2d& person) {
  double gap = 360.0;
  for (std::size_t i = 0; i < robots.size(); ++i)
    for (std::size_t j = i + 1; j < robots.size(); ++j) {
      const Eigen::Vector2d a = robots[i].true_pose().position.head<2>() - person;
      const Eigen::Vector2d b = robots[j].true_pose().position.head<2>() - person;
      gap = std::min(gap, std::abs(bearing_difference(std::atan2(a.y(), a.x()), std::atan2(b.y(), b.x()))) * 180 / M_PI);
    }
  return gap;
}

class Harness {
 public:
  explicit Harness(const Config& c) : c_(c), rng_(c.seed) {
    auto person = sim::PersonMotion::create(c.person, c.seed);
    if (!person) throw std::runtime_error(person.status().to_string());
    person_.emplace(std::move(*person));
    sim::SelfPoseErrorParams error;  // reported noise as in sim_world; no bias (not the controller's matter)
    error.bias_initial_variance.setZero();
    error.bias_walk_variance.setZero();
    for (int i = 0; i < c.robots; ++i) {
      const geometry::Pose start = c.starts.empty() ? pose_on_circle(M_PI + i * M_PI / 2, 8, 8) : c.starts[i];
      robots_.emplace_back(static_cast<std::uint32_t>(i + 1), start, c.flight, error, rng_);
      controllers_.push_back(testing::NodeRunner::create<FormationMpcNode>());
      NodeContext ctx;
      ctx.robot_id = static_cast<std::uint32_t>(i + 1);
      const Status st = controllers_.back().open(c.params, ctx);
      if (!st.ok()) throw std::runtime_error(st.to_string());
    }
  }

  Result run() {
    const double tick = 0.025, height = 1.7;
    const int ticks = static_cast<int>(c_.duration / tick), per_control = static_cast<int>(c_.control_period / tick);
    Result res;
    std::vector<std::vector<Eigen::Vector3d>> tail(robots_.size());
    for (int n = 0; n < ticks; ++n) {
      const double t = n * tick;
      if (n % per_control == 0) control(t, res);
      person_->step(tick);
      for (auto& r : robots_) r.step(tick, rng_);
      const Eigen::Vector3d centre(person_->position().x(), person_->position().y(), 0.5 * height);
      measure(centre, height, t, res);
    }
    for (auto& r : controllers_) add(res.counters, r.node<FormationMpcNode>().counters());
    return res;
  }

 private:
  void control(double t, Result& res) {
    std::vector<PoseWithCovariance> reported;
    for (auto& r : robots_) reported.push_back(r.reported_pose(rng_));
    const TimeNs now = from_seconds(t);
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      auto& ctl = controllers_[i];
      ctl.set_now(now);
      for (std::size_t j = 0; j < robots_.size(); ++j) {
        if (j == i) continue;
        ctl.set_input("teammates", reported[j], Stamp{now, 0, robots_[j].id()});
        (void)ctl.process();  // stores the teammate; no track yet: did not run
      }
      ctl.clear_input("teammates");
      ctl.set_input("pose", reported[i], Stamp{now, 0, robots_[i].id()});
      ctl.set_input("track", noisy_track(now), Stamp{now, 0, robots_[i].id()});
      const Status st = ctl.process();
      const auto* cmd = ctl.last<ControlCommand>("command");
      if (!st.ok() || !cmd) throw std::runtime_error("controller failed: " + st.to_string());
      check_bounds(*cmd, res);
      robots_[i].command(*cmd);
    }
  }

  Track noisy_track(TimeNs now) {
    std::normal_distribution<double> z(0.0, 1.0);
    Track tr;
    tr.initialized = true;
    tr.time = tr.last_update = now;
    tr.state << person_->position().x() + c_.track_position_std * z(rng_),
        person_->position().y() + c_.track_position_std * z(rng_), 0.85 + c_.track_position_std * z(rng_),
        person_->velocity().x() + c_.track_velocity_std * z(rng_),
        person_->velocity().y() + c_.track_velocity_std * z(rng_), c_.track_velocity_std * z(rng_);
    tr.covariance.setZero();
    tr.covariance.diagonal() << Eigen::Vector3d::Constant(std::pow(c_.track_position_std, 2)),
        Eigen::Vector3d::Constant(std::pow(c_.track_velocity_std, 2));
    return tr;
  }

  void check_bounds(const ControlCommand& cmd, Result& res) const {
    ++res.commands;
    const auto& p = controllers_.front().params();
    const auto& vmax = p.get<std::vector<double>>("max_velocity");
    for (int a = 0; a < 3; ++a)
      if (!(std::abs(cmd.velocity[a]) <= vmax[a] + 1e-12)) res.commands_in_bounds = false;
    if (!(std::abs(cmd.yaw_rate) <= p.get<double>("max_yaw_rate") + 1e-12)) res.commands_in_bounds = false;
  }

  void measure(const Eigen::Vector3d& centre, double height, double t, Result& res) {
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      const geometry::Pose& pose = robots_[i].true_pose();
      ++res.frames;
      res.frames_in_view += person_in_view(pose, centre, height);
      for (std::size_t j = i + 1; j < robots_.size(); ++j)
        res.min_distance = std::min(res.min_distance, (pose.position - robots_[j].true_pose().position).norm());
    }
    res.separation.push_back(min_bearing_gap_deg(robots_, centre.head<2>()));
    if (t < c_.duration - 2.0) return;
    res.distance_error.resize(robots_.size());
    res.altitude_error.resize(robots_.size());
    res.yaw_error.resize(robots_.size());
    const double samples = 2.0 / 0.025;
    const auto& p = controllers_.front().params();
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      const geometry::Pose& pose = robots_[i].true_pose();
      const Eigen::Vector2d rel = centre.head<2>() - pose.position.head<2>();
      res.distance_error[i] += std::abs(rel.norm() - p.get<double>("distance")) / samples;
      res.altitude_error[i] += std::abs(pose.position.z() - p.get<double>("altitude")) / samples;
      res.yaw_error[i] += std::abs(bearing_difference(std::atan2(rel.y(), rel.x()), pose.rpy.z())) / samples;
    }
  }

  static void add(FormationMpcCounters& sum, const FormationMpcCounters& c) {
    sum.followed += c.followed;
    sum.held += c.held;
    sum.solver_failures += c.solver_failures;
    sum.stale_teammates += c.stale_teammates;
  }

  Config c_;
  std::mt19937_64 rng_;
  std::optional<sim::PersonMotion> person_;
  std::vector<sim::SimulatedRobot> robots_;
  std::vector<testing::NodeRunner> controllers_;
};

}  // namespace mcdt::control::loop
