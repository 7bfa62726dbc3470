#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>

#include <Eigen/Core>

#include <mcdt/control/double_integrator_mpc.hpp>
#include <mcdt/control/formation_geometry.hpp>
#include <mcdt/descriptor.hpp>
#include <mcdt/geometry/frames.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/node.hpp>

#include "formation_mpc_reference.hpp"

namespace mcdt::control {

/// What the controller met and how it handled it (reported at close, read by tests).
struct FormationMpcCounters {
  std::uint64_t followed = 0;          ///< cycles that tracked the formation reference
  std::uint64_t held = 0;              ///< cycles that held position (track not trusted)
  std::uint64_t uninitialized_tracks = 0;
  std::uint64_t uncertain_tracks = 0;  ///< horizontal stddev above max_follow_std
  std::uint64_t stale_tracks = 0;      ///< last update older than max_track_age
  std::uint64_t non_finite_tracks = 0;
  std::uint64_t non_finite_poses = 0;  ///< own pose: hovered (zero velocity)
  std::uint64_t rejected_teammate_poses = 0;  ///< non-finite, or carrying this robot's id
  std::uint64_t stale_teammates = 0;   ///< dropped after teammate_timeout without news
  std::uint64_t solver_failures = 0;   ///< the QP refused: hovered with repulsion only
};

/// The paper's formation controller: per robot, a linear MPC on a double integrator
/// (dt 0.1 s, 16 steps, acceleration bounds +-5/+-5/+-2 m/s^2, velocity limits) that
/// tracks the point at D_per from the person estimate along person -> self, at H_mav,
/// moving with the track's velocity over the horizon; yaw toward the person; the
/// saturated repulsion of teammates closer than 4 m added on top (the reference's
/// potential-field layer). A decentralised spread term turns the reference bearing away
/// from teammates' bearings closer than the target separation (360/N capped at 90 deg by
/// default), from this robot's estimate and its teammates' received poses only.
///
/// The command is the plan's velocity after one step plus the repulsion, clamped to the
/// velocity limits. The model's velocity state is the last command (the pose carries no
/// velocity; the flight's velocity loop follows the command). Same ports as `formation`:
///
///   - name: controller
///     plugin: formation_mpc
///     params: {distance: 8.0, altitude: 8.0}
///     inputs:
///       track: tracker.track
///       pose: {from: world/sim.pose, accept: own}
///       teammates: {from: world/sim.pose, accept: others, policy: queue, size: 64}
class FormationMpcNode : public Node {
 public:
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  const FormationMpcCounters& counters() const { return counters_; }

 private:
  struct Teammate {
    Eigen::Vector3d position;
    TimeNs stamp = 0;
  };
  void remember_teammate(const Packet& packet);
  std::vector<Eigen::Vector3d> fresh_teammates(TimeNs now);
  bool trusted(const Track& track, TimeNs now);
  /// Follow (and set the yaw rate toward the person) or hold, by the track's trust.
  HorizonReference choose_reference(const Track& track, const geometry::Pose& pose,
                                    const std::vector<Eigen::Vector3d>& mates, TimeNs now, double& yaw_rate);
  Eigen::Vector3d plan_velocity(const Eigen::Vector3d& self, const HorizonReference& ref);

  std::optional<DoubleIntegratorMpc> mpc_;
  FormationGoal goal_;
  RepulsionParams repulsion_;
  Eigen::Vector3d max_acceleration_{5, 5, 2}, max_velocity_{3, 3, 2};
  double yaw_gain_ = 1.5, max_yaw_rate_ = 1.0, max_follow_std_ = 2.0;
  TimeNs max_track_age_ = 0, teammate_timeout_ = 0;
  std::uint32_t robot_id_ = 0;
  std::string node_name_;
  std::map<std::uint32_t, Teammate> teammates_;
  Eigen::Vector3d last_command_ = Eigen::Vector3d::Zero();
  std::array<Eigen::VectorXd, 3> warm_;
  std::optional<Eigen::Vector3d> hold_;
  FormationMpcCounters counters_;
};

}  // namespace mcdt::control
