#pragma once
// Test support: a small cooperative-tracking simulation run entirely through NodeRunner
// (box_to_world -> ekf_decel -> active_roi / full_frame, with spbc / no_bias, optionally
// with a per-robot reference tracker of the other robot's measurements for spbc), and the
// shared scene pieces (camera, observer poses, noise-free and noisy person boxes).

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <mcdt/geometry/box_measurement.hpp>
#include <mcdt/geometry/frames.hpp>
#include <mcdt/geometry/pinhole.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "active_roi_node.hpp"
#include "box_to_world_node.hpp"
#include "ekf_decel_node.hpp"
#include "fixed_crop_node.hpp"
#include "full_frame_node.hpp"
#include "no_bias_node.hpp"
#include "spbc_node.hpp"

namespace mcdt::simtest {

using geometry::BoundingBox;
using geometry::CameraIntrinsics;
using geometry::CameraMount;
using geometry::Pose;
using testing::NodeRunner;

inline CameraInfo reference_camera() {
  CameraInfo c;
  c.camera_id = "cam";
  c.intrinsics = CameraIntrinsics::reference_simulated();
  c.mount = CameraMount::reference();
  return c;
}

/// An observer at horizontal distance `dist` and altitude `alt` from `target`, at
/// bearing `phi` (rad, from the target), yawed to face the target.
inline Pose observer_pose(const Eigen::Vector3d& target, double phi, double dist = 8.0, double alt = 8.0) {
  Pose p;
  p.position = Eigen::Vector3d(target.x() + dist * std::cos(phi), target.y() + dist * std::sin(phi), alt);
  const Eigen::Vector2d d = target.head<2>() - p.position.head<2>();
  p.rpy = Eigen::Vector3d(0, 0, std::atan2(d.y(), d.x()));
  return p;
}

/// The noise-free box of an upright person of height H with centroid P (width 0.4 H).
inline std::optional<BoundingBox> true_box(const CameraInfo& cam, const Pose& pose, const Eigen::Vector3d& P,
                                           double H) {
  const Eigen::Vector3d half(0, 0, 0.5 * H);
  auto h = geometry::project_world_point(cam.intrinsics, pose, cam.mount, P + half);
  auto f = geometry::project_world_point(cam.intrinsics, pose, cam.mount, P - half);
  auto c = geometry::project_world_point(cam.intrinsics, pose, cam.mount, P);
  if (!h || !f || !c) return std::nullopt;
  const double height = f->pixel.y() - h->pixel.y();
  const double w = 0.4 * height;
  return BoundingBox{h->pixel.y(), f->pixel.y(), c->pixel.x() - 0.5 * w, c->pixel.x() + 0.5 * w};
}

inline bool inside(const RegionOfInterest& r, const BoundingBox& b) {
  return b.left >= r.x && b.right <= r.x + r.width && b.top >= r.y && b.bottom <= r.y + r.height;
}

/// The paper's detector noise (Table I) relative to the ROI; edges beyond the ROI are
/// truncated at its border. std::nullopt when missed (person < 10 % .. 30 % of the ROI
/// height, or not overlapping it) or degenerate.
inline std::optional<BoundingBox> noisy_box(const BoundingBox& t, const RegionOfInterest& roi, std::mt19937_64& rng,
                                            bool allow_miss = true, double noise_scale = 1.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double cu = 0.5 * (t.left + t.right), cv = 0.5 * (t.top + t.bottom);
  if (cu < roi.x || cu > roi.x + roi.width || cv < roi.y || cv > roi.y + roi.height) return std::nullopt;
  const double rel = t.height() / roi.height;
  if (allow_miss) {
    const double p = rel < 0.1 ? 0.0 : rel < 0.3 ? (rel - 0.1) / 0.2 : 0.97;
    if (u(rng) > p) return std::nullopt;
  }
  BoundingBox b;
  b.top = t.top + n(rng) * noise_scale * std::sqrt(0.0014) * roi.height;
  b.bottom = t.bottom + n(rng) * noise_scale * std::sqrt(0.0045) * roi.height;
  b.left = t.left + n(rng) * noise_scale * std::sqrt(0.0039) * roi.width;
  b.right = t.right + n(rng) * noise_scale * std::sqrt(0.0035) * roi.width;
  b.top = std::max(b.top, roi.y);
  b.bottom = std::min(b.bottom, roi.y + roi.height);
  b.left = std::max(b.left, roi.x);
  b.right = std::min(b.right, roi.x + roi.width);
  if (!(b.bottom > b.top + 2) || !(b.right > b.left + 1)) return std::nullopt;
  return b;
}

inline Box to_box(const BoundingBox& b, float score = 0.9f) {
  Box x;
  x.left = b.left;
  x.top = b.top;
  x.right = b.right;
  x.bottom = b.bottom;
  x.score = score;
  x.class_id = 15;
  return x;
}

/// A person walking at `speed` with a randomly wandering heading, 40 Hz steps.
class Walker {
 public:
  Walker(std::uint64_t seed, double speed = 1.4) : rng_(seed), speed_(speed) {}
  void step(double dt) {
    std::normal_distribution<double> n(0.0, 1.0);
    turn_ += (-turn_ / 2.0) * dt + 0.5 * std::sqrt(dt) * n(rng_);  // OU turn rate, ~0.35 rad/s
    heading_ += turn_ * dt;
    p_ += speed_ * dt * Eigen::Vector3d(std::cos(heading_), std::sin(heading_), 0);
  }
  Eigen::Vector3d position() const { return p_; }

 private:
  std::mt19937_64 rng_;
  double speed_;
  double heading_ = 0.3, turn_ = 0.0;
  Eigen::Vector3d p_{0, 0, 0.845};
};

enum class BiasMode { kNone, kSpbc, kNoBias };
enum class RoiMode { kActive, kFullFrame, kFixedCrop };

struct SimOptions {
  std::uint64_t seed = 1;
  double duration = 120.0;  ///< s
  double person_height = 1.69;
  BiasMode bias = BiasMode::kNone;
  RoiMode roi = RoiMode::kActive;
  Eigen::Vector3d robot1_offset = Eigen::Vector3d::Zero();  ///< reported = true + offset
  double warmup = 20.0;     ///< s excluded from the error statistics
  std::map<std::string, ParamValue> bias_params;  ///< spbc parameters (both robots)
  bool bias_on_robot2 = true;  ///< false: robot 2 runs no bias node at all
  std::optional<BiasMode> robot2_bias;  ///< robot 2's bias node when set (else `bias`)
  /// A robot running spbc also gets `reference`: an ekf_decel fed only by the OTHER
  /// robot's measurements (drone.yaml's ref_tracker).
  bool reference = false;
  double tail = 30.0;  ///< s at the end over which the tail statistics are taken
  std::map<std::string, ParamValue> b2w_params;   ///< box_to_world parameters (both robots)
  /// Detector edge-noise std relative to the paper's (Table I); box_to_world is told the
  /// same (its edge_rel_var_* scaled by its square) unless b2w_params set them.
  double edge_noise_scale = 1.0;
  /// ekf_decel's depth_rescale, for the fused and the reference trackers.
  bool depth_rescale = false;
  /// ekf_decel's update_space (fused and reference trackers): "world" or "image".
  std::string tracker_update_space = "world";
  /// spbc's reference is the true centroid at the frame (1 cm sd) instead of the reference
  /// tracker: isolates the offset estimator from the reference's own error.
  bool exact_reference = false;
};

struct SimResult {
  int frames = 0, contained = 0, track_rois = 0, detections = 0, measurements = 0;
  double rms3 = 0, rms2 = 0;  ///< fused position error after warm-up, m
  int error_samples = 0;
  Eigen::Vector3d bias1 = Eigen::Vector3d::Zero(), bias2 = Eigen::Vector3d::Zero();  ///< final estimates
  double bias1_err_mean = 0;  ///< mean |bias1 - true offset| over the second half, m
  // Over the last `tail` seconds, sampled at robot 1's frames:
  Eigen::Vector3d bias1_tail = Eigen::Vector3d::Zero(), bias2_tail = Eigen::Vector3d::Zero();  ///< mean estimates
  double bias1_err_tail = 0;  ///< mean |bias1 - true offset 1|, m
  double rel_err_tail = 0;    ///< mean |(bias1 - bias2) - (offset1 - offset2)|, m
  std::optional<nodes::SpbcNode::Stats> spbc1, spbc2;  ///< the spbc nodes' statistics at the end
  std::vector<std::string> failures;
};

inline SimResult run_cooperative_sim(const SimOptions& o) {
  SimResult res;
  const CameraInfo cam = reference_camera();
  std::mt19937_64 rng(o.seed * 7919 + 17);
  std::normal_distribution<double> n(0.0, 1.0);
  Walker walker(o.seed);

  struct Robot {
    std::uint32_t id;
    double phi;
    double phase;
    Eigen::Vector3d offset;
    std::unique_ptr<NodeRunner> b2w, roi, bias, ref;
    Packet last_bias, last_ref;
    std::uint64_t seq = 0;
  };
  std::vector<Robot> robots(2);
  robots[0].id = 1;
  robots[0].phi = 0.0;
  robots[0].phase = 0.0;
  robots[0].offset = o.robot1_offset;
  robots[1].id = 2;
  robots[1].phi = 1.75;  // ~100 deg apart
  robots[1].phase = 0.1285;
  robots[1].offset = Eigen::Vector3d::Zero();
  auto fail = [&](const std::string& what, const Status& st) {
    if (res.failures.size() < 10) res.failures.push_back(what + ": " + st.to_string());
  };
  for (auto& r : robots) {
    NodeContext ctx;
    ctx.robot_id = r.id;
    ctx.seed = o.seed + r.id;
    ctx.node_name = "mav" + std::to_string(r.id) + "/project";
    r.b2w = std::make_unique<NodeRunner>(NodeRunner::create<nodes::BoxToWorldNode>());
    std::map<std::string, ParamValue> b2w_params = o.b2w_params;
    const double s2 = o.edge_noise_scale * o.edge_noise_scale;
    for (const auto& [edge, var] : {std::pair<const char*, double>{"edge_rel_var_top", 0.0014},
                                    {"edge_rel_var_bottom", 0.0045}, {"edge_rel_var_left", 0.0039},
                                    {"edge_rel_var_right", 0.0035}}) {
      if (s2 != 1.0 && !b2w_params.count(edge)) b2w_params[edge] = var * s2;
    }
    if (auto st = r.b2w->open(b2w_params, ctx); !st.ok()) fail("open box_to_world", st);
    ctx.node_name = "mav" + std::to_string(r.id) + "/roi";
    switch (o.roi) {
      case RoiMode::kActive: r.roi = std::make_unique<NodeRunner>(NodeRunner::create<nodes::ActiveRoiNode>()); break;
      case RoiMode::kFullFrame: r.roi = std::make_unique<NodeRunner>(NodeRunner::create<nodes::FullFrameNode>()); break;
      case RoiMode::kFixedCrop: r.roi = std::make_unique<NodeRunner>(NodeRunner::create<nodes::FixedCropNode>()); break;
    }
    // This harness computes the ROI one detector period before the frame it is used on.
    std::map<std::string, ParamValue> roi_params;
    if (o.roi == RoiMode::kActive) roi_params["lead_time_ms"] = 257.0;
    if (auto st = r.roi->open(roi_params, ctx); !st.ok()) fail("open roi", st);
    ctx.node_name = "mav" + std::to_string(r.id) + "/bias";
    const BiasMode mode = r.id == 2 && o.robot2_bias ? *o.robot2_bias : o.bias;
    if (r.id == 2 && !o.bias_on_robot2) {
      // no bias node
    } else if (mode == BiasMode::kSpbc) {
      r.bias = std::make_unique<NodeRunner>(NodeRunner::create<nodes::SpbcNode>());
    } else if (mode == BiasMode::kNoBias) {
      r.bias = std::make_unique<NodeRunner>(NodeRunner::create<nodes::NoBiasNode>());
    }
    if (r.bias) {
      if (auto st = r.bias->open(mode == BiasMode::kSpbc ? o.bias_params : std::map<std::string, ParamValue>{}, ctx);
          !st.ok())
        fail("open bias", st);
    }
    if (r.bias && mode == BiasMode::kSpbc && o.reference) {
      NodeContext rctx;
      rctx.node_name = "mav" + std::to_string(r.id) + "/ref_tracker";
      r.ref = std::make_unique<NodeRunner>(NodeRunner::create<nodes::EkfDecelNode>());
      if (auto st = r.ref->open({{"depth_rescale", o.depth_rescale}, {"update_space", o.tracker_update_space}}, rctx); !st.ok()) fail("open ref_tracker", st);
    }
  }
  NodeRunner tracker = NodeRunner::create<nodes::EkfDecelNode>();
  {
    NodeContext ctx;
    ctx.node_name = "tracker";
    if (auto st = tracker.open({{"depth_rescale", o.depth_rescale}, {"update_space", o.tracker_update_space}}, ctx); !st.ok()) fail("open tracker", st);
  }
  Packet last_track;
  Eigen::Vector3d follow = walker.position();  // where the formation centres (lags the person)

  geometry::Matrix6d pose_cov = geometry::Matrix6d::Zero();
  pose_cov.diagonal() << 0.06, 0.06, 0.01, 1e-5, 1e-5, 1e-5;

  const double dt = 0.025;
  const double period = 0.257;
  std::vector<double> next{robots[0].phase + period, robots[1].phase + period};
  double se3 = 0, se2 = 0, bias_err_sum = 0;
  int bias_err_n = 0;
  Eigen::Vector3d tail1 = Eigen::Vector3d::Zero(), tail2 = Eigen::Vector3d::Zero();
  double tail_err = 0, tail_rel = 0;
  int tail_n = 0;
  for (double t = 0; t < o.duration; t += dt) {
    walker.step(dt);
    follow += (walker.position() - follow) * (dt / 1.0);
    for (std::size_t ri = 0; ri < robots.size(); ++ri) {
      if (t + 1e-9 < next[ri]) continue;
      Robot& r = robots[ri];
      next[ri] += period;
      const TimeNs now = from_seconds(t);
      const Eigen::Vector3d P = walker.position();
      const Pose true_pose = observer_pose(Eigen::Vector3d(follow.x(), follow.y(), P.z()), r.phi);
      // Reported pose: true + constant offset + white noise drawn from its covariance.
      PoseWithCovariance reported;
      reported.pose = true_pose;
      reported.pose.position += r.offset;
      for (int i = 0; i < 3; ++i) reported.pose.position[i] += std::sqrt(pose_cov(i, i)) * n(rng);
      for (int i = 0; i < 3; ++i) reported.pose.rpy[i] += std::sqrt(pose_cov(3 + i, 3 + i)) * n(rng);
      reported.covariance = pose_cov;
      const Stamp stamp{now, ++r.seq, r.id};

      // 1) ROI from the latest track, predicted to this frame (computed one period ago).
      Track uninit;
      r.roi->set_input_packet("track", last_track ? last_track : make_packet(uninit, stamp));
      r.roi->set_input("pose", reported, stamp);
      r.roi->set_input("camera", cam, stamp);
      if (r.bias && r.last_bias) r.roi->set_input_packet("bias", r.last_bias);
      r.roi->set_now(now - from_millis(257));
      if (auto st = r.roi->process(); !st.ok()) fail("roi", st);
      const RegionOfInterest* roi = r.roi->last<RegionOfInterest>("roi");
      if (!roi) continue;
      if (roi->origin == RegionOfInterest::Origin::kTrack) ++res.track_rois;
      auto tb = true_box(cam, true_pose, P, o.person_height);
      if (!tb) continue;
      ++res.frames;
      if (inside(*roi, *tb)) ++res.contained;

      // 2) Detect, project.
      Detections det;
      det.roi = *roi;
      det.image_width = cam.intrinsics.width;
      det.image_height = cam.intrinsics.height;
      if (auto nb = noisy_box(*tb, *roi, rng, true, o.edge_noise_scale)) {
        det.boxes.push_back(to_box(*nb));
        ++res.detections;
      }
      r.b2w->set_input("detections", det, stamp);
      r.b2w->set_input("pose", reported, stamp);
      r.b2w->set_input("camera", cam, stamp);
      if (r.last_bias) r.b2w->set_input_packet("bias", r.last_bias);
      if (auto st = r.b2w->process(); !st.ok()) fail("box_to_world", st);
      auto outs = r.b2w->take_outputs("measurements");
      if (outs.empty()) continue;
      const Packet meas = outs.back();
      res.measurements += int(meas.get<WorldMeasurements>()->measurements.size());

      // 3) Bias (against the track before this measurement), then the tracker.
      if (r.bias) {
        r.bias->set_input_packet("measurements", meas);
        if (last_track) r.bias->set_input_packet("track", last_track);
        if (r.ref && r.last_ref) {
          if (o.exact_reference) {
            Track exact = *r.last_ref.get<Track>();
            exact.state.head<3>() = P;
            exact.state.tail<3>().setZero();
            exact.time = now;
            exact.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
            r.bias->set_input("reference", exact, stamp);
          } else {
            r.bias->set_input_packet("reference", r.last_ref);
          }
        }
        if (auto st = r.bias->process(); !st.ok()) fail("bias", st);
        auto b = r.bias->take_outputs("bias");
        if (!b.empty()) r.last_bias = b.back();
      }
      // The other robots' reference trackers get this robot's measurements (never their own).
      for (std::size_t rj = 0; rj < robots.size(); ++rj) {
        if (rj == ri || !robots[rj].ref) continue;
        robots[rj].ref->set_input_packet("measurements", meas);
        if (auto st = robots[rj].ref->process(); !st.ok()) fail("ref_tracker", st);
        auto rt = robots[rj].ref->take_outputs("track");
        if (!rt.empty()) robots[rj].last_ref = rt.back();
      }
      tracker.set_input_packet("measurements", meas);
      if (auto st = tracker.process(); !st.ok()) fail("tracker", st);
      auto tr = tracker.take_outputs("track");
      if (!tr.empty()) last_track = tr.back();

      // 4) Statistics.
      const Track* trk = last_track.get<Track>();
      if (trk && trk->initialized && t > o.warmup) {
        const Eigen::Vector3d e = trk->state.head<3>() - P;
        se3 += e.squaredNorm();
        se2 += e.head<2>().squaredNorm();
        ++res.error_samples;
      }
      if (ri == 0 && r.last_bias && t > 0.5 * o.duration) {
        bias_err_sum += (r.last_bias.get<BiasEstimate>()->offset - r.offset).norm();
        ++bias_err_n;
      }
      if (ri == 0 && r.last_bias && t > o.duration - o.tail) {
        const Eigen::Vector3d b1 = r.last_bias.get<BiasEstimate>()->offset;
        const Eigen::Vector3d b2 =
            robots[1].last_bias ? robots[1].last_bias.get<BiasEstimate>()->offset : Eigen::Vector3d::Zero();
        tail1 += b1;
        tail2 += b2;
        tail_err += (b1 - r.offset).norm();
        tail_rel += ((b1 - b2) - (r.offset - robots[1].offset)).norm();
        ++tail_n;
      }
    }
  }
  if (res.error_samples > 0) {
    res.rms3 = std::sqrt(se3 / res.error_samples);
    res.rms2 = std::sqrt(se2 / res.error_samples);
  }
  if (robots[0].last_bias) res.bias1 = robots[0].last_bias.get<BiasEstimate>()->offset;
  if (robots[1].last_bias) res.bias2 = robots[1].last_bias.get<BiasEstimate>()->offset;
  if (bias_err_n > 0) res.bias1_err_mean = bias_err_sum / bias_err_n;
  if (tail_n > 0) {
    res.bias1_tail = tail1 / tail_n;
    res.bias2_tail = tail2 / tail_n;
    res.bias1_err_tail = tail_err / tail_n;
    res.rel_err_tail = tail_rel / tail_n;
  }
  for (std::size_t ri = 0; ri < robots.size(); ++ri) {
    if (!robots[ri].bias) continue;
    if (auto* n = dynamic_cast<nodes::SpbcNode*>(&robots[ri].bias->node<Node>())) {
      (ri == 0 ? res.spbc1 : res.spbc2) = n->stats();
    }
  }
  return res;
}

}  // namespace mcdt::simtest
