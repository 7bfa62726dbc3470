#pragma once

#include <map>

#include <Eigen/Core>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/node.hpp>

namespace mcdt::control {

/// A simple formation behaviour: hold a horizontal distance and an altitude to the
/// tracked person, face it, and keep clear of teammates. It stands in for the paper's
/// MPC formation controller until that lands (same ports).
///
/// The goal is the point at `distance` from the person estimate along person -> self, at
/// `altitude`; the velocity command is a saturated proportional step toward it, plus a
/// saturated repulsion from teammates closer than `avoid_radius`. The robot follows the
/// track only while it is initialized and its horizontal position stddev is below
/// `max_follow_std`; otherwise it hovers (the closed loop must not chase a bad estimate).
///
///   - name: controller
///     plugin: formation
///     inputs:
///       track: tracker.track
///       pose: world/sim.pose            # accept: own
///       teammates: {from: rx_pose.out, policy: queue, size: 16}
class FormationNode : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Track> kTrack{"track"};
  static constexpr Input<PoseWithCovariance> kPose{"pose"};
  static constexpr Input<PoseWithCovariance> kTeammates{"teammates"};
  static constexpr Output<ControlCommand> kCommand{"command"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;

 private:
  double distance_ = 8, altitude_ = 8, gain_ = 0.5, max_speed_ = 2, yaw_gain_ = 1.5, max_yaw_rate_ = 1;
  double max_follow_std_ = 2.0, avoid_radius_ = 4.0, avoid_gain_ = 1.0, avoid_max_ = 1.5;
  std::uint32_t robot_id_ = 0;
  std::map<std::uint32_t, Eigen::Vector3d> teammates_;
};

}  // namespace mcdt::control
