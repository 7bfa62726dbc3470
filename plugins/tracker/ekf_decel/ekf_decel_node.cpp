#include "ekf_decel_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>

#include <mcdt/log.hpp>
#include <mcdt/estimation/covariance.hpp>
#include <mcdt/estimation/kalman.hpp>
#include <mcdt/messages/world_measurement.hpp>

namespace mcdt::nodes {

using estimation::PersonState;
using estimation::PositionMeasurement;

namespace {


/// The smallest "symmetric" upper bound of two covariances D (positive definite) and A:
/// S = D^1/2 V max(L, 1) V^T D^1/2 with D^-1/2 A D^-1/2 = V L V^T; S >= D and S >= A.
Eigen::Matrix3d upper_bound(const Eigen::Matrix3d& D, const Eigen::Matrix3d& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ed(D);
  const Eigen::Matrix3d Dh = ed.eigenvectors() * ed.eigenvalues().cwiseSqrt().asDiagonal() *
                             ed.eigenvectors().transpose();
  const Eigen::Matrix3d Dih = ed.eigenvectors() * ed.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
                              ed.eigenvectors().transpose();
  Eigen::Matrix3d W = Dih * A * Dih;
  W = 0.5 * (W + W.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ew(W);
  const Eigen::Matrix3d M =
      ew.eigenvectors() * ew.eigenvalues().cwiseMax(1.0).asDiagonal() * ew.eigenvectors().transpose();
  Eigen::Matrix3d S = Dh * M * Dh;
  return 0.5 * (S + S.transpose());
}

}  // namespace

NodeDescriptor EkfDecelNode::describe() {
  return NodeDescriptor("ekf_decel", NodeKind::kTracker,
                        "EKF person tracker: exponentially decelerating model, sequential fusion of every "
                        "robot's measurements in capture-time order (out-of-sequence cache), chi-square gate, "
                        "nearest neighbour per message.")
      .input(kMeasurements, "world measurements from this and other robots (use policy: queue)")
      .output(kTrack, "the fused track after every processed message")
      .param(ParamSpec::Double("velocity_decay_time_s").def(3.0).range(0.01, 1e9)
          .doc("T_v: velocity decays to 10 % in this time, s"))
      .param(ParamSpec::DoubleList("velocity_noise").def({0.5, 0.5, 0.1}).range(0.0, 1e6).length(3)
          .doc("velocity variance added per second (x, y, z), m^2/s^3"))
      .param(ParamSpec::DoubleList("position_noise").def({0.0, 0.0, 0.0}).range(0.0, 1e6).length(3)
          .doc("extra position random walk (x, y, z), m^2/s"))
      .param(ParamSpec::DoubleList("initial_variance").def({100, 100, 10, 1, 1, 0.5}).range(1e-9, 1e9).length(6)
          .doc("initial covariance diagonal [x, y, z, vx, vy, vz], m^2 and (m/s)^2"))
      .param(ParamSpec::Double("init_inflation").def(4.0).range(1.0, 1e6)
          .doc("a new track's position covariance bounds init_inflation * Q of its first measurement"))
      .param(ParamSpec::Int("cache_size").def(30).range(1, 10000).doc("out-of-sequence cache length, measurements"))
      .param(ParamSpec::Double("gate_probability").def(0.99).range(0.5, 0.999999)
          .doc("chi-square(3) gate: a true measurement passes with this probability"))
      .param(param_int("confirm_hits", 3, 1, 1000,
                     "M: a track is confirmed after M hits (the starting detection included) among its first N "
                     "frames"))
      .param(param_int("confirm_frames", 5, 1, 1000,
                     "N: frames a tentative track has to reach M hits; then it is deleted (own detector runs, and "
                     "a teammate's runs that hit)"))
      .param(param_double("start_max_sd", 10.0, 0.01, 1e9,
                 "a measurement known worse than this along some axis starts no track (a box cut by the ROI), m"))
      .param(param_double("confirm_max_speed", 2.0, 0.0, 100.0,
                 "a tentative track's detections agree when the person could have walked between them at "
                 "this speed (inside the gate_probability chi-square gate), m/s"))
      .param(param_double("lost_after_s", 2.0, 0.01, 1e9,
                 "T: a confirmed track without a gated update for this long is lost (search again), s"))
      .param(param_double("ground_z", 0.0, -1e4, 1e4, "the ground plane's height in the world frame, m"))
      .param(param_double("ground_variance", 1.0, 0.0, 1e4,
                 "how well the ground plane is known in the world frame (the self-pose altitude error), m^2"))
      .param(param_double("ground_gate_probability", 0.99, 0.5, 0.999999,
                 "confirmation needs the centroid height inside this chi-square(1) gate around ground_z + h/2"))
      .param(param_double("ground_max_variance", 4.0, 1e-6, 1e6,
                 "confirmation needs the track's height variance below this (its height known well enough to be "
                 "on the ground), m^2"))
      .param(param_double("person_height_mean", 1.69, 0.3, 3.0, "person height prior mean (the ground check), m"))
      .param(param_double("person_height_stddev", 0.10, 0.0, 1.0, "person height prior stddev, m"))
      .param(ParamSpec::Bool("depth_rescale").def(false)
          .doc("scale each measurement's covariance to the predicted depth (removes the bias toward the "
               "camera of depth-dependent weights; makes late-measurement re-filtering approximate)"))
      .param(ParamSpec::String("update_space").def("world").one_of({"world", "image"})
          .doc("update with z and Q (world) or with the measurement's box in pixels by an iterated EKF "
               "(image; needs box_to_world's attach_box)"))
      .param(ParamSpec::Double("reset_gap_s").def(10.0).range(0.01, 1e9)
          .doc("a message this much newer than the track restarts it, s"))
      .param(ParamSpec::Double("backward_jump_s").def(1.0).range(0.0, 1e9)
          .doc("a message older than the cache by more than this (a clock jump) restarts the track, s"))
      .param(ParamSpec::Int("reinit_after_rejections").def(5).range(0, 100000)
          .doc("restart from the newest after this many consecutive gated-out measurements (0: never)"));
}

Status EkfDecelNode::open(const Params& p, const NodeContext& context) {
  name_ = context.node_name;
  robot_id_ = context.robot_id;
  estimation::DeceleratingModelParams mp;
  mp.velocity_decay_time = p.get<double>("velocity_decay_time_s");
  const auto& vn = p.get<std::vector<double>>("velocity_noise");
  const auto& pn = p.get<std::vector<double>>("position_noise");
  const auto& iv = p.get<std::vector<double>>("initial_variance");
  mp.velocity_noise = Eigen::Vector3d(vn[0], vn[1], vn[2]);
  mp.position_noise = Eigen::Vector3d(pn[0], pn[1], pn[2]);
  for (int i = 0; i < 6; ++i) mp.initial_variance[i] = iv[std::size_t(i)];
  auto model = estimation::ExponentialDecelerationModel::create(mp);
  if (!model) return model.status().with_context("ekf_decel");
  model_ = *model;
  filter_options_.capacity = std::size_t(p.get<std::int64_t>("cache_size"));
  filter_options_.gate_probability = p.get<double>("gate_probability");
  if (auto g = estimation::ChiSquareGate::make(3, *filter_options_.gate_probability); !g) {
    return g.status().with_context("ekf_decel: gate_probability");
  }
  init_inflation_ = p.get<double>("init_inflation");
  estimation::TrackLifecycleOptions life;
  life.confirm_hits = std::size_t(p.get<std::int64_t>("confirm_hits"));
  life.confirm_frames = std::size_t(p.get<std::int64_t>("confirm_frames"));
  life.lost_after_s = p.get<double>("lost_after_s");
  auto lifecycle = estimation::TrackLifecycle::create(life);
  if (!lifecycle) return lifecycle.status().with_context("ekf_decel: confirm_hits / confirm_frames / lost_after_s");
  lifecycle_ = *lifecycle;
  agreement_.gate_probability = *filter_options_.gate_probability;
  agreement_.max_speed = p.get<double>("confirm_max_speed");
  initiator_.max_sd = p.get<double>("start_max_sd");
  ground_.ground_z = p.get<double>("ground_z");
  ground_.ground_variance = p.get<double>("ground_variance");
  ground_.gate_probability = p.get<double>("ground_gate_probability");
  ground_.max_variance = p.get<double>("ground_max_variance");
  ground_.person_height_mean = p.get<double>("person_height_mean");
  ground_.person_height_stddev = p.get<double>("person_height_stddev");
  MCDT_RETURN_IF_ERROR(ground_.validate().with_context("ekf_decel"));
  seed_.reset();
  depth_rescale_ = p.get<bool>("depth_rescale");
  filter_options_.box_updates = p.get<std::string>("update_space") == "image";
  reset_gap_ = p.get<double>("reset_gap_s");
  backward_jump_ = p.get<double>("backward_jump_s");
  reinit_after_ = std::size_t(p.get<std::int64_t>("reinit_after_rejections"));
  filter_.reset();
  box_updates_past_ = box_fallbacks_past_ = 0;
  epoch_set_ = false;
  stats_ = {};
  return OkStatus();
}

void EkfDecelNode::retire_filter() {
  if (!filter_) return;
  box_updates_past_ += filter_->box_updates();
  box_fallbacks_past_ += filter_->box_fallbacks();
  filter_.reset();
}

std::size_t EkfDecelNode::box_updates() const {
  return box_updates_past_ + (filter_ ? filter_->box_updates() : 0);
}

std::size_t EkfDecelNode::box_fallbacks() const {
  return box_fallbacks_past_ + (filter_ ? filter_->box_fallbacks() : 0);
}

std::size_t EkfDecelNode::accepted_updates() const {
  if (!filter_) return 0;
  const std::size_t g = filter_->gated_out();
  return inserted_ > g ? inserted_ - g : 0;
}

void EkfDecelNode::start(const PositionMeasurement& m, bool new_track) {
  PersonState s = model_.initial_state(m.z, m.time);
  const Eigen::Matrix3d D = s.covariance.topLeftCorner<3, 3>();
  s.covariance.topLeftCorner<3, 3>() = upper_bound(D, init_inflation_ * m.R);
  retire_filter();
  filter_.emplace(model_, s, filter_options_);
  cached_times_.clear();
  base_time_ = m.time;
  history_.assign(1, m);
  history_complete_ = true;
  inserted_ = 0;
  last_accepted_ = m.time;
  reject_streak_ = 0;
  if (new_track) {
    lifecycle_->start();
    agreement_.start(m.z, m.R, m.time);
    ++stats_.starts;
  }
}

bool EkfDecelNode::insert(const PositionMeasurement& m) {
  const std::size_t gated_before = filter_->gated_out();
  auto r = filter_->insert(m);
  if (!r) {  // validated before; only a numerical failure can land here
    ++stats_.invalid;
    stats_.last_reason = "filter rejected a measurement: " + r.status().message();
    return false;
  }
  if (*r == estimation::InsertOutcome::kDroppedTooOld) {
    ++stats_.dropped_too_old;
    return false;
  }
  ++stats_.fused;
  ++inserted_;
  if (*r == estimation::InsertOutcome::kReordered) ++stats_.reordered;
  cached_times_.insert(std::upper_bound(cached_times_.begin(), cached_times_.end(), m.time), m.time);
  while (cached_times_.size() > filter_options_.capacity) {
    base_time_ = cached_times_.front();
    cached_times_.pop_front();
  }
  if (history_complete_) {
    history_.push_back(m);
    if (history_.size() > filter_options_.capacity + 1) {
      history_complete_ = false;
      history_.clear();
    }
  }
  const bool accepted = filter_->gated_out() <= gated_before;
  if (accepted) {
    last_accepted_ = std::max(last_accepted_, m.time);
    reject_streak_ = 0;
  } else {
    ++stats_.gated_out;
    ++reject_streak_;
  }
  if (reinit_after_ > 0 && reject_streak_ >= reinit_after_) {
    ++stats_.resets_rejections;
    stats_.last_reason = "track restarted after " + std::to_string(reject_streak_) +
                         " consecutive gated-out measurements";
    start(m);
    return true;  // the new track's first hit
  }
  return accepted;
}

void EkfDecelNode::rebuild(const PositionMeasurement& m) {
  std::vector<PositionMeasurement> all = history_;
  all.push_back(m);
  std::stable_sort(all.begin(), all.end(),
                   [](const PositionMeasurement& a, const PositionMeasurement& b) { return a.time < b.time; });
  const std::uint64_t starts = stats_.starts;
  const std::uint64_t fused = stats_.fused;
  start(all.front(), /*new_track=*/false);
  for (std::size_t i = 1; i < all.size(); ++i) insert(all[i]);
  // A rebuild is one logical insert: keep the counters of the original ones.
  stats_.starts = starts;
  stats_.fused = fused + 1;
  ++stats_.rebuilt;
}

Status EkfDecelNode::process(ProcessContext& ctx) {
  const WorldMeasurements* wm = ctx.get(kMeasurements);
  if (!wm) return ctx.did_not_run("ekf_decel: no measurements packet on this run");
  ++stats_.messages;
  const TimeNs capture = ctx.stamp().capture_time;
  if (!epoch_set_) {
    epoch_ = capture;
    epoch_set_ = true;
  }
  const double t = to_s(capture);

  // ---- valid candidates --------------------------------------------------------------
  std::vector<PositionMeasurement> cands;
  std::vector<float> scores;
  std::string invalid_reason;
  for (std::size_t i = 0; i < wm->measurements.size(); ++i) {
    const WorldMeasurement& w = wm->measurements[i];
    ++stats_.measurements;
    Status st = w.z.allFinite() ? estimation::check_positive_definite(w.covariance, "Q")
                                : InvalidArgument("z has a NaN/inf entry");
    if (!st.ok()) {
      ++stats_.invalid;
      invalid_reason = "measurement " + std::to_string(i) + " of robot " + std::to_string(wm->robot_id) +
                       " rejected: " + st.message();
      stats_.last_reason = invalid_reason;
      continue;
    }
    cands.push_back(PositionMeasurement{t, w.z, w.covariance, int(wm->robot_id), std::nullopt});
    if (filter_options_.box_updates) {
      if (w.box) {
        cands.back().box = w.box;
      } else {
        ++stats_.without_box;
      }
    }
    scores.push_back(w.score);
  }
  if (!wm->measurements.empty() && cands.empty()) {
    return ctx.did_not_run("ekf_decel: no valid measurement in the message (never fused): " + invalid_reason);
  }

  drop_if_lost(t);  // before fusing: a stale confirmed track must not take this measurement
  const Hit hit = cands.empty() ? Hit::kNone : fuse(cands, scores, *wm, t);
  // A teammate's run that did not hit says nothing about this track: it may have looked
  // elsewhere. This robot's own runs all count (its ROI follows the track).
  const bool own = wm->robot_id == robot_id_;
  if (hit != Hit::kStarted && (own || hit == Hit::kGated)) lifecycle_->frame(hit == Hit::kGated);
  advance_lifecycle(t);
  publish(ctx, t, capture);
  return OkStatus();
}

EkfDecelNode::Hit EkfDecelNode::fuse(const std::vector<PositionMeasurement>& cands, const std::vector<float>& scores,
                                     const WorldMeasurements& wm, double t) {
  if (filter_ && t - filter_->latest().time > reset_gap_) {
    ++stats_.resets_gap;
    stats_.last_reason = "track restarted after a gap of " + std::to_string(t - filter_->latest().time) + " s";
    retire_filter();
  }
  if (!filter_) {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < cands.size(); ++i)
      if (initiator_.may_start(cands[i].R) && (!best || scores[i] > scores[*best])) best = i;
    if (!best) {
      stats_.not_started += cands.size();
      return Hit::kNone;
    }
    start(cands[*best]);
    stats_.fused += 1;
    stats_.nn_discarded += cands.size() - 1;
    return Hit::kStarted;
  }
  // Nearest neighbour against the state at the message time (newest, for late ones).
  PersonState ref = filter_->latest();
  if (t > ref.time) {
    if (auto pr = filter_->predicted(t)) ref = *pr;
  }
  std::size_t best = 0;
  double best_nis = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const Eigen::Vector3d y = cands[i].z - ref.mean.head<3>();
    const double d2 = estimation::mahalanobis_squared<3>(y, ref.covariance.topLeftCorner<3, 3>() + cands[i].R);
    if (d2 < best_nis) {
      best_nis = d2;
      best = i;
    }
  }
  stats_.nn_discarded += cands.size() - 1;
  PositionMeasurement m = cands[best];
  if (depth_rescale_ && wm.robot_pose.pose.position.allFinite()) {
    // A converted measurement's covariance grows with its own measured depth, so an
    // EKF weights the boxes that came out too near more: a bias toward the camera.
    // Evaluated at the predicted depth instead, the weight no longer depends on the
    // measurement's own error (docs/math.md).
    const Eigen::Vector3d cam = wm.robot_pose.pose.position;
    const double d_meas = (m.z - cam).norm(), d_pred = (ref.mean.head<3>() - cam).norm();
    if (d_meas > 1e-3 && d_pred > 1e-3) m.R *= std::clamp((d_pred * d_pred) / (d_meas * d_meas), 0.25, 4.0);
  }
  if (m.time >= base_time_) {
    const std::uint64_t starts = stats_.starts;
    const bool accepted = insert(m);
    if (stats_.starts != starts) return Hit::kStarted;  // restarted after repeated rejections
    if (!accepted) return Hit::kNone;
    if (lifecycle_->status() != TrackStatus::kTentative) return Hit::kGated;
    if (!agreement_.agrees(m.z, m.R, m.time)) {
      ++stats_.disagreeing;
      return Hit::kNone;
    }
    agreement_.add(m.z, m.R, m.time);
    return Hit::kGated;
  }
  if (filter_->latest().time - m.time > backward_jump_) {
    ++stats_.resets_backward;
    stats_.last_reason = "track restarted: capture time jumped back " +
                         std::to_string(filter_->latest().time - m.time) + " s, beyond the cache";
    start(m);
    stats_.fused += 1;
    return Hit::kStarted;
  }
  if (history_complete_) {
    const std::size_t before = accepted_updates();
    rebuild(m);
    return accepted_updates() > before ? Hit::kGated : Hit::kNone;
  }
  ++stats_.dropped_too_old;
  stats_.last_reason = "measurement older than the cache dropped";
  return Hit::kNone;
}

void EkfDecelNode::advance_lifecycle(double t) {
  if (!filter_) return;
  if (lifecycle_->ready()) {
    const PersonState& s = filter_->latest();
    const bool grounded = ground_.consistent(s.mean.z(), s.covariance(2, 2));
    if (!grounded) ++stats_.not_grounded;
    lifecycle_->confirm(grounded);
    if (lifecycle_->status() == TrackStatus::kConfirmed) {
      ++stats_.confirmations;
      seed_.reset();
    }
  }
  if (lifecycle_->failed()) {
    ++stats_.tentative_deleted;
    stats_.last_reason = "tentative track deleted: fewer than M hits in its N frames, or not on the ground";
    retire_filter();
    lifecycle_->remove();
  }
  drop_if_lost(t);
}

void EkfDecelNode::drop_if_lost(double t) {
  if (filter_ && lifecycle_->lost(t, last_accepted_)) {
    ++stats_.lost;
    stats_.last_reason = "confirmed track lost: no gated update for " + std::to_string(t - last_accepted_) + " s";
    Seed seed{filter_->latest(), last_accepted_, lifecycle_->track_id()};
    retire_filter();
    lifecycle_->remove();
    seed_ = seed;
  }
}

void EkfDecelNode::publish(ProcessContext& ctx, double t, TimeNs capture) {
  Track track;
  track.track_id = !filter_ && seed_ ? seed_->track_id : lifecycle_->track_id();
  track.status = filter_ ? lifecycle_->status() : TrackStatus::kSearch;
  track.initialized = track.status == TrackStatus::kConfirmed;
  if (filter_ || seed_) {
    PersonState s = filter_ ? filter_->latest() : seed_->state;
    if (filter_ && t > s.time) {
      if (auto pr = filter_->predicted(t)) s = *pr;
    }
    track.has_estimate = true;
    track.time = to_ns(s.time);
    track.state = s.mean;
    track.covariance = s.covariance;
    track.last_update = to_ns(filter_ ? last_accepted_ : seed_->last_update);
  } else {
    track.time = capture;
    track.last_update = 0;
  }
  // In search the last estimate keeps its own time; the packet is as new as the message
  // (what follows it, the search ROI, must not look stale).
  const Stamp out_stamp{filter_ ? track.time : capture, ++out_seq_, robot_id_};
  ctx.emit(kTrack, std::move(track), out_stamp);
}

void EkfDecelNode::close() {
  mcdt::logf(mcdt::LogLevel::kInfo,
               "%s: ekf_decel: %llu messages, %llu measurements, %llu invalid, %llu fused, %llu gated out, "
               "%llu nn-discarded, %llu reordered, %llu too old, %llu rebuilt, %llu starts "
               "(resets: %llu gap, %llu backward, %llu rejections); %llu confirmed, %llu tentative deleted "
               "(%llu not on the ground, %llu disagreeing detections), %llu lost, %llu too vague to start%s\n",
               name_.c_str(), (unsigned long long)stats_.messages, (unsigned long long)stats_.measurements,
               (unsigned long long)stats_.invalid, (unsigned long long)stats_.fused,
               (unsigned long long)stats_.gated_out, (unsigned long long)stats_.nn_discarded,
               (unsigned long long)stats_.reordered, (unsigned long long)stats_.dropped_too_old,
               (unsigned long long)stats_.rebuilt, (unsigned long long)stats_.starts,
               (unsigned long long)stats_.resets_gap, (unsigned long long)stats_.resets_backward,
               (unsigned long long)stats_.resets_rejections, (unsigned long long)stats_.confirmations,
               (unsigned long long)stats_.tentative_deleted, (unsigned long long)stats_.not_grounded,
               (unsigned long long)stats_.disagreeing,
               (unsigned long long)stats_.lost, (unsigned long long)stats_.not_started,
               filter_options_.box_updates
                   ? ("; image space: " + std::to_string(box_updates()) + " box updates, " +
                      std::to_string(box_fallbacks()) + " fell back to z, " + std::to_string(stats_.without_box) +
                      " without a box")
                         .c_str()
                   : "");
}

}  // namespace mcdt::nodes
