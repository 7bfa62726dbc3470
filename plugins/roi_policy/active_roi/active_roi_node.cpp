#include "active_roi_node.hpp"

#include <algorithm>
#include <cstdio>

#include <mcdt/log.hpp>
#include <mcdt/estimation/covariance.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/track.hpp>

namespace mcdt::nodes {

namespace {

ParamSpec list3(std::string name, std::vector<double> def, std::string doc) {
  return ParamSpec::DoubleList(std::move(name)).def(std::move(def)).range(0.0, 1e6).length(3).doc(std::move(doc));
}

}  // namespace

NodeDescriptor ActiveRoiNode::describe() {
  return NodeDescriptor("active_roi", NodeKind::kRoiPolicy,
                        "Next detection ROI from the track predicted to the next detection: head and feet "
                        "back-projected with k-sigma margins, fixed aspect, whole image when lost.")
      .input(kTrack, "the fused person track (trigger)")
      .input(kPose, "this robot's self-pose (latest)")
      .input(kCamera, "intrinsics, mount and image size (latest)")
      .optional_input(kBias, "self-position offset; the pose used is position - offset (latest)")
      .optional_input(kDetections,
                                  "this robot's detector output (latest): the search moves one window per new "
                                  "detector output")
      .output(kRoi, "where the detector should look next, full-image pixels")
      .param(ParamSpec::Double("lead_time_ms").def(0.0).range(0.0, 60000.0)
          .doc("predict the track to now + this: when the ROI will be used, ms (0: the detector starts its next "
               "frame right after the zero-time detector -> tracker -> roi chain has run)"))
      .param(ParamSpec::Double("k_sigma").def(3.0).range(0.0, 20.0)
          .doc("margin above the head and below the feet, in standard deviations"))
      .param(ParamSpec::Double("aspect").def(4.0 / 3.0).range(0.1, 10.0).doc("ROI width : height"))
      .param(ParamSpec::Double("min_height_px").def(30.0).range(0.0, 1e5).doc("smallest ROI height, px"))
      .param(ParamSpec::Double("max_height_factor").def(0.0).range(0.0, 1e3)
          .doc("largest ROI height as a multiple of the predicted person height (0: no bound; the paper's "
               "30 % detectability limit gives 3.33)"))
      .param(ParamSpec::Double("lost_timeout_s").def(3.0).range(0.0, 1e6)
          .doc("whole image when the track was not updated for this long, s"))
      .param(ParamSpec{"search", ParamType::kString, std::string("whole_image"), {}, {}, {"whole_image", "footprint"},
                       {}, "with no track to follow: the whole image, or one ground-footprint window per run"})
      .param(param_double("search_fill", 0.375, 0.05, 0.95,
                 "footprint search: a prior-height person at a window's range fills this share of its height"))
      .param(param_double("search_max_range_m", 40.0, 1.0, 1e4, "footprint search: farthest ground searched, m"))
      .param(param_double("search_seed_radius_m", 3.0, 0.0, 1e4,
                 "after a loss: search the windows within this of the last estimate first, m"))
      .param(param_double("search_person_speed", 2.0, 0.0, 100.0,
                 "after a loss: that radius grows at this walking speed since the last update, m/s"))
      .param(ParamSpec{"search_start", ParamType::kString, std::string("nearest"), {}, {}, {"nearest", "image_centre"},
                       {}, "footprint search without a lost track to start from: nearest ground first, or the windows "
                           "nearest the image centre first (where the robot points its camera)"})
      .param(param_double("ground_z", 0.0, -1e4, 1e4, "footprint search: the ground plane's world height, m"))
      .param(ParamSpec::Double("person_height_mean").def(1.69).range(0.3, 3.0).doc("person height prior mean, m"))
      .param(ParamSpec::Double("person_height_stddev").def(0.10).range(0.0, 1.0).doc("person height prior stddev, m"))
      .param(ParamSpec::Double("velocity_decay_time_s").def(3.0).range(0.01, 1e9)
          .doc("T_v of the prediction model (as the tracker), s"))
      .param(list3("velocity_noise", {0.5, 0.5, 0.1}, "velocity noise of the prediction model, m^2/s^3"))
      .param(list3("position_noise", {0.0, 0.0, 0.0}, "position random walk of the prediction model, m^2/s"));
}

Status ActiveRoiNode::open(const Params& p, const NodeContext& context) {
  name_ = context.node_name;
  estimation::DeceleratingModelParams mp;
  mp.velocity_decay_time = p.get<double>("velocity_decay_time_s");
  const auto& vn = p.get<std::vector<double>>("velocity_noise");
  const auto& pn = p.get<std::vector<double>>("position_noise");
  mp.velocity_noise = Eigen::Vector3d(vn[0], vn[1], vn[2]);
  mp.position_noise = Eigen::Vector3d(pn[0], pn[1], pn[2]);
  auto model = estimation::ExponentialDecelerationModel::create(mp);
  if (!model) return model.status().with_context("active_roi");
  model_ = *model;
  options_.k_sigma = p.get<double>("k_sigma");
  options_.aspect = p.get<double>("aspect");
  options_.min_height_px = p.get<double>("min_height_px");
  options_.max_height_factor = p.get<double>("max_height_factor");
  options_.height.mean = p.get<double>("person_height_mean");
  options_.height.stddev = p.get<double>("person_height_stddev");
  lead_ = from_millis(p.get<double>("lead_time_ms"));
  lost_timeout_ = p.get<double>("lost_timeout_s");
  search_footprint_ = p.get<std::string>("search") == "footprint";
  search_seed_radius_ = p.get<double>("search_seed_radius_m");
  person_speed_ = p.get<double>("search_person_speed");
  geometry::SearchWindowOptions so;
  so.fill = p.get<double>("search_fill");
  so.aspect = options_.aspect;
  so.max_range = p.get<double>("search_max_range_m");
  so.ground_z = p.get<double>("ground_z");
  so.height = options_.height;
  search_ = SearchCycle(so, p.get<std::string>("search_start") == "image_centre" ? geometry::SearchStart::kImageCentre
                                                                                : geometry::SearchStart::kNearest);
  stats_ = {};
  return OkStatus();
}

Status ActiveRoiNode::process(ProcessContext& ctx) {
  const Track* track = ctx.get(kTrack);
  if (!track) return ctx.did_not_run("active_roi: no track packet on this run");
  const CameraInfo* cam = ctx.get(kCamera);
  if (!cam) return ctx.did_not_run("active_roi: no camera info yet on 'camera': the image size is unknown");
  ++stats_.runs;
  const geometry::CameraIntrinsics& K = cam->intrinsics;

  const PoseWithCovariance* pose_in = ctx.get(kPose);
  const bool pose_ok = pose_in && geometry::validate_pose(*pose_in).ok();
  PoseWithCovariance pose = pose_ok ? *pose_in : PoseWithCovariance{};
  if (const BiasEstimate* b = ctx.get(kBias); b && pose_ok) {
    if (b->offset.allFinite() && estimation::check_covariance(b->covariance, "bias").ok()) {
      pose.pose.position -= b->offset;
      pose.covariance.topLeftCorner<3, 3>() += b->covariance;
    }
  }
  auto fallback = [&](const std::string& category, const std::string& why) {
    ++stats_.fallbacks;
    ++stats_.fallback_reasons[category];
    stats_.last_reason = why;
    if (search_footprint_ && pose_ok) {
      if (auto w = search_window(ctx, *cam, pose, *track); w) {
        ++stats_.search_windows;
        ctx.emit(kRoi, *w);
        return OkStatus();
      }
    }
    RegionOfInterest roi{0, 0, double(K.width), double(K.height), RegionOfInterest::Origin::kFallback};
    ctx.emit(kRoi, roi);
    return OkStatus();
  };

  const bool followable = track->initialized || track->status == TrackStatus::kTentative;
  if (!followable) return fallback("uninitialized", "no tentative or confirmed track: search");
  // A confirmed track ends the search; a tentative one only interrupts it (a ghost must
  // not send the cycle back to its first window).
  if (track->initialized) search_.reset();
  if (!track->state.allFinite()) return fallback("invalid_track", "track state has a NaN/inf entry: whole image");
  if (Status st = estimation::check_covariance(track->covariance, "track covariance"); !st.ok()) {
    return fallback("invalid_track", st.message() + ": whole image");
  }
  const TimeNs now = ctx.now();
  if (seconds(now - track->last_update) > lost_timeout_) {
    return fallback("lost", "track not updated for " + std::to_string(seconds(now - track->last_update)) +
                                " s (> lost_timeout_s): whole image");
  }
  if (!pose_in) return fallback("no_pose", "no self-pose yet on 'pose': whole image");
  if (Status st = geometry::validate_pose(*pose_in); !st.ok()) {
    return fallback("bad_pose", "invalid self-pose (" + st.message() + "): whole image");
  }

  estimation::PersonState s;
  s.mean = track->state;
  s.covariance = track->covariance;
  s.time = 0;
  const TimeNs target = std::max(track->time, now + lead_);
  if (Status st = model_.predict(s, seconds(target - track->time)); !st.ok()) {
    return fallback("invalid_track", st.message());
  }
  auto roi = geometry::compute_active_roi(K, pose, cam->mount, s.mean.head<3>(),
                                          s.covariance.topLeftCorner<3, 3>(), options_);
  if (!roi) return fallback("invalid_input", roi.status().message() + ": whole image");
  if (roi->use_whole_image()) {
    return fallback(geometry::to_string(roi->status),
                    std::string("predicted person ") + geometry::to_string(roi->status) + ": whole image");
  }
  ++stats_.from_track;
  ctx.emit(kRoi, RegionOfInterest{roi->rect.x, roi->rect.y, roi->rect.width, roi->rect.height,
                                   RegionOfInterest::Origin::kTrack});
  return OkStatus();
}

std::optional<RegionOfInterest> ActiveRoiNode::search_window(ProcessContext& ctx, const CameraInfo& cam,
                                                            const PoseWithCovariance& pose, const Track& track) {
  std::optional<SearchCycle::Seed> seed;
  if (track.has_estimate && track.state.head<3>().allFinite()) {
    const double elapsed = std::max(0.0, seconds(ctx.now() - track.last_update));
    seed = SearchCycle::Seed{track.track_id, track.state.head<3>(), search_seed_radius_ + person_speed_ * elapsed};
  }
  const Packet used = ctx.input(kDetections);
  const Detections* det = used.get<Detections>();
  auto w = search_.next(cam.intrinsics, pose.pose, cam.mount, seed, det, det ? used.stamp().capture_time : 0);
  if (!w || !w->has_value()) return std::nullopt;
  const geometry::ImageRect& r = **w;
  return RegionOfInterest{r.x, r.y, r.width, r.height, RegionOfInterest::Origin::kSearch};
}

void ActiveRoiNode::close() {
  std::string reasons;
  for (const auto& [k, v] : stats_.fallback_reasons) reasons += " " + k + "=" + std::to_string(v);
  mcdt::logf(mcdt::LogLevel::kInfo, "%s: active_roi: %llu runs, %llu from the track, %llu whole-image fallbacks;%s\n",
               name_.c_str(), (unsigned long long)stats_.runs, (unsigned long long)stats_.from_track,
               (unsigned long long)stats_.fallbacks, reasons.empty() ? " none" : reasons.c_str());
}

}  // namespace mcdt::nodes
