#include "formation_mpc_node.hpp"

#include <algorithm>
#include <cmath>

#include <mcdt/log.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/pose.hpp>

namespace mcdt::control {

namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d vec3(const Params& p, const char* name) {
  const auto& v = p.get<std::vector<double>>(name);
  return {v[0], v[1], v[2]};
}

/// The previous plan shifted by one step (its last input repeated): the warm start.
Eigen::VectorXd shifted(const Eigen::VectorXd& a) {
  if (a.size() < 2) return a;
  Eigen::VectorXd out(a.size());
  out.head(a.size() - 1) = a.tail(a.size() - 1);
  out[a.size() - 1] = a[a.size() - 1];
  return out;
}

}  // namespace

NodeDescriptor FormationMpcNode::describe() {
  return NodeDescriptor("formation_mpc", NodeKind::kController,
                        "MPC formation: distance, altitude, heading to the person; teammate repulsion; bearing spread.")
      .input(kTrack, "fused person estimate")
      .input(kPose, "own self-pose")
      .optional_input(kTeammates, "other robots' self-poses, by stamp.robot_id (use policy: queue)")
      .output(kCommand, "world velocity and yaw rate, stamped with this robot's id")
      .param(ParamSpec::Double("distance").def(8.0).range(0.5, 500.0)
          .doc("horizontal distance to keep to the person (D_per), m"))
      .param(ParamSpec::Double("altitude").def(8.0).range(0.5, 500.0).doc("altitude to keep (H_mav), m"))
      .param(ParamSpec::Double("dt").def(0.1).range(0.01, 1.0).doc("MPC step, s"))
      .param(ParamSpec::Int("steps").def(16).range(1, 100).doc("MPC horizon, steps"))
      .param(ParamSpec::DoubleList("max_acceleration").def({5.0, 5.0, 2.0}).range(0.01, 100.0).length(3)
          .doc("acceleration bounds x, y, z, m/s^2 (hard)"))
      .param(ParamSpec::DoubleList("max_velocity").def({3.0, 3.0, 2.0}).range(0.01, 30.0).length(3)
          .doc("velocity limits x, y, z, m/s (soft over the horizon, hard on the command)"))
      .param(ParamSpec::Double("position_weight").def(1.0).range(0.0, 1e4)
          .doc("MPC weight of the position error, 1/m^2"))
      .param(ParamSpec::Double("velocity_weight").def(0.3).range(0.0, 1e4)
          .doc("MPC weight of the velocity error, s^2/m^2"))
      .param(ParamSpec::Double("acceleration_weight").def(0.02).range(1e-6, 1e4)
          .doc("MPC weight of the acceleration, s^4/m^2"))
      .param(ParamSpec::Double("velocity_limit_weight").def(1000.0).range(0.0, 1e8)
          .doc("MPC penalty weight of the soft velocity limits"))
      .param(ParamSpec::Double("yaw_gain").def(1.5).range(0.0, 20.0).doc("yaw error -> yaw rate, 1/s"))
      .param(ParamSpec::Double("max_yaw_rate").def(1.0).range(0.0, 10.0).doc("yaw-rate limit, rad/s"))
      .param(ParamSpec::Double("max_follow_std").def(2.0).range(0.0, 1e3)
          .doc("follow only while the horizontal position stddev is below, m"))
      .param(ParamSpec::Double("max_track_age").def(5.0).range(0.0, 600.0)
          .doc("follow only while the track's last update is this recent, s"))
      .param(ParamSpec::Double("avoid_radius").def(4.0).range(0.0, 100.0).doc("teammates closer than this repel, m"))
      .param(ParamSpec::Double("avoid_gain").def(1.0).range(0.0, 100.0)
          .doc("repulsion per metre of intrusion, m/s per m"))
      .param(ParamSpec::Double("avoid_max").def(1.5).range(0.0, 30.0).doc("repulsion limit, m/s"))
      .param(ParamSpec::Double("separation_deg").def(0.0).range(0.0, 180.0)
          .doc("target bearing separation of teammates, deg (0: 360/N)"))
      .param(ParamSpec::Double("max_separation_deg").def(90.0).range(1.0, 180.0)
          .doc("cap of the separation, deg (90: best for two-view triangulation)"))
      .param(ParamSpec::Double("spread_gain").def(0.5).range(0.0, 10.0)
          .doc("bearing correction -> bearing rate, 1/s (0: no spread)"))
      .param(ParamSpec::Double("max_spread_speed").def(1.5).range(0.0, 30.0)
          .doc("tangential speed limit of the spread, m/s"))
      .param(ParamSpec::Double("teammate_timeout").def(1.0).range(0.01, 600.0)
          .doc("forget a teammate's pose this old, s"));
}

Status FormationMpcNode::open(const Params& p, const NodeContext& context) {
  DoubleIntegratorMpcParams mp;
  mp.dt = p.get<double>("dt");
  mp.steps = static_cast<int>(p.get<std::int64_t>("steps"));
  mp.position_weight = p.get<double>("position_weight");
  mp.velocity_weight = p.get<double>("velocity_weight");
  mp.acceleration_weight = p.get<double>("acceleration_weight");
  mp.velocity_limit_weight = p.get<double>("velocity_limit_weight");
  auto mpc = DoubleIntegratorMpc::create(mp);
  if (!mpc) return mpc.status().with_context("formation_mpc parameters");
  mpc_ = std::move(*mpc);
  goal_.distance = p.get<double>("distance");
  goal_.altitude = p.get<double>("altitude");
  goal_.separation = p.get<double>("separation_deg") * kDeg;
  goal_.max_separation = p.get<double>("max_separation_deg") * kDeg;
  if (goal_.separation > goal_.max_separation)
    return InvalidArgument("separation_deg " + std::to_string(p.get<double>("separation_deg")) +
                           " exceeds max_separation_deg " + std::to_string(p.get<double>("max_separation_deg")));
  goal_.spread_gain = p.get<double>("spread_gain");
  goal_.max_spread_speed = p.get<double>("max_spread_speed");
  repulsion_ = {p.get<double>("avoid_radius"), p.get<double>("avoid_gain"), p.get<double>("avoid_max")};
  max_acceleration_ = vec3(p, "max_acceleration");
  max_velocity_ = vec3(p, "max_velocity");
  yaw_gain_ = p.get<double>("yaw_gain");
  max_yaw_rate_ = p.get<double>("max_yaw_rate");
  max_follow_std_ = p.get<double>("max_follow_std");
  max_track_age_ = from_seconds(p.get<double>("max_track_age"));
  teammate_timeout_ = from_seconds(p.get<double>("teammate_timeout"));
  robot_id_ = context.robot_id;
  node_name_ = context.node_name;
  return OkStatus();
}

void FormationMpcNode::remember_teammate(const Packet& packet) {
  const auto* mate = packet.get<PoseWithCovariance>();
  if (!mate) return;
  if (packet.stamp().robot_id == robot_id_ || !mate->pose.position.allFinite()) {
    ++counters_.rejected_teammate_poses;
    return;
  }
  const Teammate fresh{mate->pose.position, packet.stamp().capture_time};
  auto [it, inserted] = teammates_.emplace(packet.stamp().robot_id, fresh);
  if (!inserted && fresh.stamp >= it->second.stamp) it->second = fresh;  // never go back to an older pose
}

std::vector<Eigen::Vector3d> FormationMpcNode::fresh_teammates(TimeNs now) {
  std::vector<Eigen::Vector3d> out;
  for (auto it = teammates_.begin(); it != teammates_.end();) {
    if (now - it->second.stamp > teammate_timeout_) {
      ++counters_.stale_teammates;
      it = teammates_.erase(it);
    } else {
      out.push_back(it->second.position);
      ++it;
    }
  }
  return out;
}

bool FormationMpcNode::trusted(const Track& track, TimeNs now) {
  if (!track.state.allFinite() || !track.covariance.allFinite()) return ++counters_.non_finite_tracks, false;
  if (!track.initialized) return ++counters_.uninitialized_tracks, false;
  const double horizontal_var = track.covariance(0, 0) + track.covariance(1, 1);
  if (!(horizontal_var >= 0.0) || std::sqrt(horizontal_var) >= max_follow_std_)
    return ++counters_.uncertain_tracks, false;
  if (now - track.last_update > max_track_age_) return ++counters_.stale_tracks, false;
  return true;
}

Eigen::Vector3d FormationMpcNode::plan_velocity(const Eigen::Vector3d& self, const HorizonReference& ref) {
  Eigen::Vector3d velocity;
  for (int axis = 0; axis < 3; ++axis) {
    auto plan = mpc_->plan({self[axis], last_command_[axis]}, ref.position.row(axis).transpose(),
                           ref.velocity.row(axis).transpose(), {max_acceleration_[axis], max_velocity_[axis]},
                           shifted(warm_[axis]));
    if (!plan) {
      // Only non-finite numbers reach here (bounds and sizes are checked at open): hover.
      if (++counters_.solver_failures == 1)
        log(LogLevel::kWarning, node_name_ + ": MPC refused the problem, hovering: " + plan.status().message());
      warm_ = {};
      return Eigen::Vector3d::Zero();
    }
    velocity[axis] = plan->velocity[0];
    warm_[axis] = plan->acceleration;
  }
  return velocity;
}

HorizonReference FormationMpcNode::choose_reference(const Track& track, const geometry::Pose& pose,
                                                   const std::vector<Eigen::Vector3d>& mates, TimeNs now,
                                                   double& yaw_rate) {
  const int steps = mpc_->params().steps;
  if (!trusted(track, now)) {
    ++counters_.held;
    if (!hold_) hold_ = pose.position;
    return hold_reference(*hold_, steps);
  }
  ++counters_.followed;
  hold_.reset();
  PersonPrediction person;
  person.velocity = track.state.tail<3>();
  person.position = track.state.head<3>() + std::max(0.0, seconds(now - track.time)) * person.velocity;
  const bool tie_positive =
      std::all_of(teammates_.begin(), teammates_.end(), [&](const auto& m) { return robot_id_ < m.first; });
  yaw_rate = yaw_rate_toward(person, pose.position, last_command_, pose.rpy.z(), yaw_gain_, max_yaw_rate_);
  return follow_reference(goal_, person, pose.position, mates, tie_positive, steps, mpc_->params().dt);
}

Status FormationMpcNode::process(ProcessContext& ctx) {
  if (const Packet mate = ctx.input(kTeammates)) remember_teammate(mate);
  const Track* track = ctx.get(kTrack);
  const PoseWithCovariance* pose = ctx.get(kPose);
  if (!track || !pose) return ctx.did_not_run("waiting for track and pose");
  const Stamp out_stamp{ctx.stamp().capture_time, ctx.stamp().sequence, robot_id_};
  const TimeNs now = ctx.now();
  ControlCommand cmd;
  if (!pose->pose.position.allFinite() || !std::isfinite(pose->pose.rpy.z())) {
    // Without a position there is nothing to hold: hover, and start the model afresh.
    if (++counters_.non_finite_poses == 1) log(LogLevel::kWarning, node_name_ + ": non-finite own pose, hovering");
    last_command_.setZero();
    warm_ = {};
    ctx.emit(kCommand, cmd, out_stamp);
    return OkStatus();
  }
  const Eigen::Vector3d self = pose->pose.position;
  const std::vector<Eigen::Vector3d> mates = fresh_teammates(now);
  const HorizonReference ref = choose_reference(*track, pose->pose, mates, now, cmd.yaw_rate);
  const Eigen::Vector3d velocity = plan_velocity(self, ref) + teammate_repulsion(self, mates, repulsion_);
  cmd.velocity = velocity.cwiseMax(-max_velocity_).cwiseMin(max_velocity_);
  last_command_ = cmd.velocity;
  ctx.emit(kCommand, cmd, out_stamp);
  return OkStatus();
}

void FormationMpcNode::close() {
  const FormationMpcCounters& c = counters_;
  logf(LogLevel::kInfo,
       "%s: followed %llu, held %llu (uninitialized %llu, uncertain %llu, stale %llu, non-finite %llu tracks); "
       "non-finite poses %llu, rejected teammate poses %llu, stale teammates %llu, solver failures %llu",
       node_name_.c_str(), (unsigned long long)c.followed, (unsigned long long)c.held,
       (unsigned long long)c.uninitialized_tracks, (unsigned long long)c.uncertain_tracks,
       (unsigned long long)c.stale_tracks, (unsigned long long)c.non_finite_tracks,
       (unsigned long long)c.non_finite_poses, (unsigned long long)c.rejected_teammate_poses,
       (unsigned long long)c.stale_teammates, (unsigned long long)c.solver_failures);
}

}  // namespace mcdt::control
