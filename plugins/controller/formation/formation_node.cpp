#include "formation_node.hpp"

#include <cmath>

#include <mcdt/messages/command.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/track.hpp>

namespace mcdt::control {

namespace {
Eigen::Vector3d saturate(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}
}  // namespace

NodeDescriptor FormationNode::describe() {
  return NodeDescriptor("formation", NodeKind::kController,
                        "Holds distance and altitude to the tracked person, faces it, avoids teammates.")
      .input(kTrack, "fused person estimate")
      .input(kPose, "own self-pose")
      .optional_input(kTeammates, "other robots' self-poses, by stamp.robot_id")
      .output(kCommand, "world velocity and yaw rate, stamped with this robot's id")
      .param(ParamSpec::Double("distance").def(8.0).range(0.5, 500.0)
          .doc("horizontal distance to keep to the person (D_per), m"))
      .param(ParamSpec::Double("altitude").def(8.0).range(0.5, 500.0).doc("altitude to keep (H_mav), m"))
      .param(ParamSpec::Double("gain").def(0.5).range(0.0, 10.0)
          .doc("proportional gain position error -> velocity, 1/s"))
      .param(ParamSpec::Double("max_speed").def(2.0).range(0.0, 30.0).doc("velocity command limit, m/s"))
      .param(ParamSpec::Double("yaw_gain").def(1.5).range(0.0, 20.0).doc("yaw error -> yaw rate, 1/s"))
      .param(ParamSpec::Double("max_yaw_rate").def(1.0).range(0.0, 10.0).doc("yaw-rate limit, rad/s"))
      .param(ParamSpec::Double("max_follow_std").def(2.0).range(0.0, 1e3)
          .doc("follow only while the horizontal position stddev is below, m"))
      .param(ParamSpec::Double("avoid_radius").def(4.0).range(0.0, 100.0).doc("teammates closer than this repel, m"))
      .param(ParamSpec::Double("avoid_gain").def(1.0).range(0.0, 100.0)
          .doc("repulsion per metre of intrusion, m/s per m"))
      .param(ParamSpec::Double("avoid_max").def(1.5).range(0.0, 30.0).doc("repulsion limit, m/s"));
}

Status FormationNode::open(const Params& p, const NodeContext& context) {
  distance_ = p.get<double>("distance");
  altitude_ = p.get<double>("altitude");
  gain_ = p.get<double>("gain");
  max_speed_ = p.get<double>("max_speed");
  yaw_gain_ = p.get<double>("yaw_gain");
  max_yaw_rate_ = p.get<double>("max_yaw_rate");
  max_follow_std_ = p.get<double>("max_follow_std");
  avoid_radius_ = p.get<double>("avoid_radius");
  avoid_gain_ = p.get<double>("avoid_gain");
  avoid_max_ = p.get<double>("avoid_max");
  robot_id_ = context.robot_id;
  return OkStatus();
}

Status FormationNode::process(ProcessContext& ctx) {
  // The newest teammate pose (any robot); over successive runs every teammate is seen.
  if (const Packet mate = ctx.input(kTeammates)) {
    const auto* p = mate.get<PoseWithCovariance>();
    if (p && mate.stamp().robot_id != robot_id_ && p->pose.position.allFinite())
      teammates_[mate.stamp().robot_id] = p->pose.position;
  }
  const Track* track = ctx.get(kTrack);
  const PoseWithCovariance* pose = ctx.get(kPose);
  if (!track || !pose) return ctx.did_not_run("waiting for track and pose");
  if (!track->state.allFinite() || !pose->pose.position.allFinite())
    return InvalidArgument("non-finite track or pose");

  ControlCommand cmd;
  const Eigen::Vector3d self = pose->pose.position;
  const double horizontal_std = std::sqrt(track->covariance(0, 0) + track->covariance(1, 1));
  const bool follow = track->initialized && horizontal_std < max_follow_std_;
  if (follow) {
    const Eigen::Vector3d person = track->state.head<3>();
    Eigen::Vector2d away = (self - person).head<2>();
    if (away.norm() < 1e-6) away = Eigen::Vector2d(1, 0);
    const Eigen::Vector2d goal_xy = person.head<2>() + distance_ * away.normalized();
    const Eigen::Vector3d goal(goal_xy.x(), goal_xy.y(), altitude_);
    cmd.velocity = saturate(gain_ * (goal - self), max_speed_);
    const double yaw_wanted = std::atan2(person.y() - self.y(), person.x() - self.x());
    const double yaw_error = std::remainder(yaw_wanted - pose->pose.rpy.z(), 2 * M_PI);
    cmd.yaw_rate = std::clamp(yaw_gain_ * yaw_error, -max_yaw_rate_, max_yaw_rate_);
  }
  Eigen::Vector3d repulsion = Eigen::Vector3d::Zero();
  for (const auto& [id, p] : teammates_) {
    const Eigen::Vector3d d = self - p;
    const double dist = d.norm();
    if (dist < avoid_radius_ && dist > 1e-6) repulsion += avoid_gain_ * (avoid_radius_ - dist) * d / dist;
  }
  cmd.velocity += saturate(repulsion, avoid_max_);
  ctx.emit(kCommand, cmd, Stamp{ctx.stamp().capture_time, ctx.stamp().sequence, robot_id_});
  return OkStatus();
}

}  // namespace mcdt::control
