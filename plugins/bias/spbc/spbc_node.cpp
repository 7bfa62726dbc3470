#include "spbc_node.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/LU>

#include <mcdt/log.hpp>
#include <mcdt/estimation/covariance.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/messages/world_measurement.hpp>

namespace mcdt::nodes {

namespace {

ParamSpec list3(std::string name, std::vector<double> def, double lo, std::string doc) {
  return ParamSpec::DoubleList(std::move(name)).def(std::move(def)).range(lo, 1e6).length(3).doc(std::move(doc));
}
Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

NodeDescriptor SpbcNode::describe() {
  return NodeDescriptor("spbc", NodeKind::kBias,
                        "Self-pose (position) bias correction: a Kalman filter on this robot's position offset, "
                        "observed as own measurement minus a reference track of the other robots' measurements "
                        "(or, without one, minus the fused track).")
      .input(kMeasurements, "this robot's own measurements (trigger; wire accept: own)")
      .optional_input(kTrack, "the fused track (latest); biased toward zero by the own-measurement share - "
                              "used only without a reference")
      .optional_input(kReference, "a track built WITHOUT this robot's measurements (latest), e.g. a tracker fed by "
                                  "the others' measurements only: an independent residual")
      .output(kBias, "position offset o and covariance; corrected = reported - o")
      .param(ParamSpec::Double("decay_time_s").def(30.0).range(0.1, 1e9)
          .doc("the offset decays to 10 % in this time without updates, s"))
      .param(list3("process_noise", {0.02, 0.02, 0.02}, 0.0, "offset variance added per second (x, y, z), m^2/s"))
      .param(list3("initial_variance", {1.0, 1.0, 3.0}, 1e-9, "initial offset variances (x, y, z), m^2"))
      .param(ParamSpec::Double("gate_probability").def(0.99).range(0.5, 0.999999)
          .doc("chi-square(3) gate on the offset innovation; outside it the measurement is not used"))
      .param(ParamSpec::String("residual").def("auto").one_of({"auto", "reference", "track"})
          .doc("what the own measurement is compared with: auto (reference from its first packet on, "
               "track until then), reference only, or track only"))
      .param(ParamSpec::Bool("measurements_corrected").def(true)
          .doc("box_to_world already removed this node's last published offset (its bias input is wired)"))
      .param(ParamSpec::String("update_space").def("world").one_of({"world", "image"})
          .doc("observe the offset as z - p in world (the reference's) or as the own box against the box "
               "p predicts (image; needs box_to_world's attach_box)"))
      .param(ParamSpec::Double("velocity_decay_time_s").def(3.0).range(0.01, 1e9)
          .doc("T_v of the model predicting the track to z's time, s"))
      .param(list3("velocity_noise", {0.5, 0.5, 0.1}, 0.0, "velocity noise of that model, m^2/s^3"));
}

Status SpbcNode::open(const Params& p, const NodeContext& context) {
  name_ = context.node_name;
  robot_id_ = context.robot_id;
  estimation::PoseBiasParams bp;
  bp.decay_time = p.get<double>("decay_time_s");
  bp.process_noise = vec3(p.get<std::vector<double>>("process_noise"));
  bp.initial_variance = vec3(p.get<std::vector<double>>("initial_variance"));
  auto f = estimation::PoseBiasFilter::create(bp);
  if (!f) return f.status().with_context("spbc");
  filter_ = *f;
  estimation::DeceleratingModelParams mp;
  mp.velocity_decay_time = p.get<double>("velocity_decay_time_s");
  mp.velocity_noise = vec3(p.get<std::vector<double>>("velocity_noise"));
  auto m = estimation::ExponentialDecelerationModel::create(mp);
  if (!m) return m.status().with_context("spbc");
  model_ = *m;
  auto g = estimation::ChiSquareGate::make(3, p.get<double>("gate_probability"));
  if (!g) return g.status().with_context("spbc");
  gate_ = *g;
  corrected_ = p.get<bool>("measurements_corrected");
  image_space_ = p.get<std::string>("update_space") == "image";
  const std::string& residual = p.get<std::string>("residual");
  residual_ = residual == "reference" ? Residual::kReference
              : residual == "track"   ? Residual::kTrack
                                      : Residual::kAuto;
  seen_reference_ = false;
  started_ = false;
  previous_pose_.reset();
  published_.setZero();
  stats_ = {};
  return OkStatus();
}

Status SpbcNode::process(ProcessContext& ctx) {
  const WorldMeasurements* wm = ctx.get(kMeasurements);
  if (!wm) return ctx.did_not_run("spbc: no measurements packet on this run");
  if (robot_id_ != 0 && wm->robot_id != robot_id_) {
    ++stats_.foreign;
    return ctx.did_not_run("spbc: measurements of robot " + std::to_string(wm->robot_id) +
                           " refused: only this robot's own (" + std::to_string(robot_id_) +
                           ") observe its bias; wire the input with accept: own");
  }
  ++stats_.messages;
  const TimeNs capture = ctx.stamp().capture_time;
  if (!started_) {
    epoch_ = capture;
    filter_.reset(0.0);
    started_ = true;
  }
  const double t = seconds(capture - epoch_);
  MCDT_RETURN_IF_ERROR(filter_.predict(t).with_context("spbc"));

  const Track* reference = ctx.get(kReference);
  if (reference) seen_reference_ = true;
  const bool use_reference =
      residual_ == Residual::kReference || (residual_ == Residual::kAuto && seen_reference_);
  const Track* track = use_reference ? reference : ctx.get(kTrack);
  const char* which = use_reference ? "reference" : "track";
  const Eigen::Vector3d applied = corrected_ ? published_ : Eigen::Vector3d::Zero();
  if (wm->measurements.empty()) {
    // nothing to learn from
  } else if (!track || !track->initialized) {
    ++stats_.no_track;
    stats_.last_reason = std::string("no initialized ") + which + ": offset not updated";
  } else if (!track->state.allFinite() ||
             !estimation::check_covariance(track->covariance, "track covariance").ok()) {
    ++stats_.invalid;
    stats_.last_reason = std::string(which) + " has NaN/inf or a non-PSD covariance: not used";
  } else {
    // The track at the measurement's capture time.
    auto predicted = track_at(*track, capture);
    if (!predicted) return predicted.status().with_context("spbc");
    const estimation::PersonState& s = *predicted;
    const Eigen::Vector3d p = s.mean.head<3>();
    const Eigen::Matrix3d Ppp = s.covariance.topLeftCorner<3, 3>();
    // Linearise at this robot's previous pose: independent of this frame's pose noise.
    // (A copy only then: the boxes carry their camera and pose.)
    std::vector<WorldMeasurement> relinearised;
    if (image_space_ && previous_pose_ && capture - previous_pose_time_ <= from_seconds(1.0)) {
      relinearised = wm->measurements;
      for (auto& w : relinearised)
        if (w.box) w.box->linearization_pose = *previous_pose_;
    }
    const std::vector<WorldMeasurement>& own = relinearised.empty() ? wm->measurements : relinearised;
    std::size_t best = own.size();
    double best_nis = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < own.size(); ++i) {
      const WorldMeasurement& w = own[i];
      auto d2 = use_box(w) ? filter_.nis_box(*w.box, p, Ppp, applied) : filter_.nis(w.z, w.covariance, p, Ppp, applied);
      if (!d2) {
        ++stats_.invalid;
        stats_.last_reason = "measurement " + std::to_string(i) + " not used: " + d2.status().message();
        continue;
      }
      if (*d2 < best_nis) {
        best_nis = *d2;
        best = i;
      }
    }
    if (best < own.size()) {
      if (!gate_.accepts(best_nis)) {
        ++stats_.gated_out;
        stats_.last_reason = "nearest own measurement outside the gate (NIS " + std::to_string(best_nis) + ")";
      } else {
        const WorldMeasurement& w = own[best];
        const bool box = use_box(w);
        if (image_space_ && !w.box) ++stats_.without_box;
        auto r = box ? filter_.update_box(*w.box, p, Ppp, applied, nullptr)
                     : filter_.update(w.z, w.covariance, p, Ppp, applied, nullptr);
        if (!r) {
          ++stats_.invalid;
          stats_.last_reason = r.status().message();
        } else {
          ++stats_.updates;
          ++(use_reference ? stats_.updates_reference : stats_.updates_track);
          if (box) ++stats_.box_updates;
          const Eigen::Matrix3d noise = w.covariance + Ppp;
          stats_.noise_variance_sum += noise.diagonal();
          stats_.information_sum += noise.inverse().diagonal();
          stats_.nis_sum += best_nis;
        }
      }
    }
  }
  if (wm->robot_pose.pose.position.allFinite() && wm->robot_pose.pose.rpy.allFinite()) {
    previous_pose_ = wm->robot_pose.pose;
    previous_pose_time_ = capture;
  }
  BiasEstimate out;
  out.offset = filter_.offset();
  out.covariance = filter_.covariance();
  published_ = out.offset;
  ctx.emit(kBias, out);
  return OkStatus();
}

Result<estimation::PersonState> SpbcNode::track_at(const Track& track, TimeNs capture) const {
  estimation::PersonState s;
  s.mean = track.state;
  s.covariance = track.covariance;
  s.time = 0;
  const double dt = seconds(capture - track.time);
  if (dt >= 0) {
    MCDT_RETURN_IF_ERROR(model_.predict(s, dt));
  } else {
    s.mean.head<3>() += dt * s.mean.tail<3>();  // slightly newer track: step back linearly
  }
  return s;
}

void SpbcNode::close() {
  const Eigen::Vector3d o = filter_.offset();
  mcdt::logf(mcdt::LogLevel::kInfo,
               "%s: spbc: %llu messages, %llu updates (%llu against the reference, %llu against the fused "
               "track), %llu gated out, %llu without track, %llu invalid, %llu foreign; offset (%.3f, %.3f, "
               "%.3f) m\n",
               name_.c_str(), (unsigned long long)stats_.messages, (unsigned long long)stats_.updates,
               (unsigned long long)stats_.updates_reference, (unsigned long long)stats_.updates_track,
               (unsigned long long)stats_.gated_out, (unsigned long long)stats_.no_track,
               (unsigned long long)stats_.invalid, (unsigned long long)stats_.foreign, o.x(), o.y(), o.z());
}

}  // namespace mcdt::nodes
