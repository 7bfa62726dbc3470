#include "box_to_world_node.hpp"

#include <cmath>
#include <cstdio>

#include <mcdt/log.hpp>
#include <mcdt/estimation/covariance.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/world_measurement.hpp>

namespace mcdt::nodes {

NodeDescriptor BoxToWorldNode::describe() {
  return NodeDescriptor("box_to_world", NodeKind::kProjection,
                        "Person boxes -> world measurements z with covariance Q (one per box), "
                        "from the self-pose, the camera and an upright-person height prior; "
                        "optional self-position bias correction.")
      .input(kDetections, "boxes of one frame, full-image pixels (trigger)")
      .input(kPose, "the robot's self-pose with 6x6 covariance (queue: every pose enters the history)")
      .input(kCamera, "intrinsics and camera mount (latest)")
      .optional_input(kBias, "self-position offset to remove before projecting (latest; feedback edge from spbc)")
      .output(kMeasurements, "one world measurement per accepted box, stamp of the detections")
      .param(ParamSpec::Double("person_height_mean").def(1.69).range(0.3, 3.0).doc("person height prior mean mu_H, m"))
      .param(ParamSpec::Double("person_height_stddev").def(0.10).range(0.0, 1.0)
          .doc("person height prior stddev sigma_H, m"))
      .param(ParamSpec::Double("edge_rel_var_top").def(0.0014).range(0.0, 1.0)
          .doc("top-edge variance relative to the ROI height^2 (paper Table I)"))
      .param(ParamSpec::Double("edge_rel_var_bottom").def(0.0045).range(0.0, 1.0)
          .doc("bottom-edge variance relative to the ROI height^2"))
      .param(ParamSpec::Double("edge_rel_var_left").def(0.0039).range(0.0, 1.0)
          .doc("left-edge variance relative to the ROI width^2"))
      .param(ParamSpec::Double("edge_rel_var_right").def(0.0035).range(0.0, 1.0)
          .doc("right-edge variance relative to the ROI width^2"))
      .param(ParamSpec::Double("edge_box_rel_var_top").def(0.0).range(0.0, 1.0)
          .doc("top-edge variance relative to the BOX height^2, added (person-relative detectors)"))
      .param(ParamSpec::Double("edge_box_rel_var_bottom").def(0.0).range(0.0, 1.0)
          .doc("bottom-edge variance relative to the box height^2, added"))
      .param(ParamSpec::Double("edge_box_rel_var_left").def(0.0).range(0.0, 1.0)
          .doc("left-edge variance relative to the box width^2, added"))
      .param(ParamSpec::Double("edge_box_rel_var_right").def(0.0).range(0.0, 1.0)
          .doc("right-edge variance relative to the box width^2, added"))
      .param(ParamSpec::Double("truncation_tolerance_px").def(1.0).range(0.0, 100.0)
          .doc("an edge this close to the ROI border is truncated: variance (ROI side)^2/4, px"))
      .param(ParamSpec::String("propagation").def("unscented").one_of({"unscented", "first_order"})
          .doc("covariance propagation through the solve"))
      .param(ParamSpec::String("mean").def("propagated").one_of({"propagated", "point", "debiased"})
          .doc("reported z: propagated (E[P]), point (solve at nominal inputs) or debiased"))
      .param(ParamSpec::Double("min_score").def(0.0).range(0.0, 1.0)
          .doc("boxes with a lower detector score are skipped"))
      .param(ParamSpec::Int("class_id").def(-1).range(-1.0, 1e6).doc("only boxes of this class id are used (-1: any)"))
      .param(ParamSpec::Double("max_pose_gap_ms").def(100.0).range(0.0, 1e6)
          .doc("a frame is projected only with a pose within this time of its capture time, ms"))
      .param(ParamSpec::Bool("attach_box").def(true)
          .doc("send each measurement's box, camera and pose along, for trackers and spbc that update "
               "in image space (update_space: image); false sends z and Q only"));
}

Status BoxToWorldNode::open(const Params& p, const NodeContext& context) {
  name_ = context.node_name;
  robot_id_ = context.robot_id;
  attach_box_ = p.get<bool>("attach_box");
  height_.mean = p.get<double>("person_height_mean");
  height_.stddev = p.get<double>("person_height_stddev");
  noise_.rel_var_top = p.get<double>("edge_rel_var_top");
  noise_.rel_var_bottom = p.get<double>("edge_rel_var_bottom");
  noise_.rel_var_left = p.get<double>("edge_rel_var_left");
  noise_.rel_var_right = p.get<double>("edge_rel_var_right");
  noise_.truncation_tolerance_px = p.get<double>("truncation_tolerance_px");
  noise_.box_rel_var_top = p.get<double>("edge_box_rel_var_top");
  noise_.box_rel_var_bottom = p.get<double>("edge_box_rel_var_bottom");
  noise_.box_rel_var_left = p.get<double>("edge_box_rel_var_left");
  noise_.box_rel_var_right = p.get<double>("edge_box_rel_var_right");
  options_.propagation = p.get<std::string>("propagation") == "first_order"
                             ? geometry::Propagation::kFirstOrder
                             : geometry::Propagation::kUnscented;
  const std::string& mean = p.get<std::string>("mean");
  options_.mean = mean == "point"      ? geometry::MeasurementMean::kPoint
                  : mean == "debiased" ? geometry::MeasurementMean::kDebiased
                                       : geometry::MeasurementMean::kPropagated;
  min_score_ = p.get<double>("min_score");
  class_id_ = static_cast<int>(p.get<std::int64_t>("class_id"));
  max_pose_gap_ = from_millis(p.get<double>("max_pose_gap_ms"));
  stats_ = {};
  return OkStatus();
}

Status BoxToWorldNode::reject_frame(ProcessContext& ctx, const std::string& category,
                                    const std::string& why) {
  ++stats_.frames_rejected;
  ++stats_.reasons[category];
  stats_.last_reason = why;
  return ctx.did_not_run("box_to_world: frame rejected: " + why);
}

void BoxToWorldNode::reject_box(const std::string& category, const std::string& why) {
  ++stats_.boxes_rejected;
  ++stats_.reasons[category];
  stats_.last_reason = why;
}

Status BoxToWorldNode::process(ProcessContext& ctx) {
  if (const Packet p = ctx.input(kPose)) {
    auto pose = p.share<PoseWithCovariance>();
    if (pose && pose != last_pose_) {  // a latest port shows the same packet on every run
      last_pose_ = pose;
      Status st = geometry::validate_pose(*pose);
      if (st.ok()) st = estimation::check_covariance(pose->covariance, "self-pose covariance");
      bad_pose_ = st.ok() ? std::string() : st.message();
      if (st.ok()) poses_.add(p.stamp().capture_time, *pose);
    }
  }
  const Detections* det = ctx.get(kDetections);
  if (!det) return OkStatus();  // a pose-only run: the pose went into the history
  ++stats_.frames;
  stats_.boxes += det->boxes.size();

  // ---- whole-frame inputs ------------------------------------------------------------
  if (!bad_pose_.empty()) return reject_frame(ctx, "bad_pose", "invalid self-pose: " + bad_pose_);
  if (poses_.empty()) {
    return reject_frame(ctx, "no_pose", "no self-pose received yet on input 'pose' (is localization connected?)");
  }
  const std::optional<PoseWithCovariance> pose_at_capture = poses_.at(ctx.stamp().capture_time, max_pose_gap_);
  if (!pose_at_capture) {
    return reject_frame(ctx, "no_pose_at_capture",
                        "no self-pose within " + std::to_string(seconds(max_pose_gap_) * 1e3) +
                            " ms of the frame's capture time (newest pose " +
                            std::to_string(seconds(ctx.stamp().capture_time - poses_.newest_time()) * 1e3) +
                            " ms before it)");
  }
  const PoseWithCovariance* pose_in = &*pose_at_capture;
  auto camera = ctx.input(kCamera).share<CameraInfo>();
  if (!camera) {
    return reject_frame(ctx, "no_camera",
                        "no camera info received yet on input 'camera' (connect the camera's info output)");
  }
  if (camera != valid_camera_) {
    Status st = camera->intrinsics.validate();
    if (st.ok()) st = camera->mount.validate();
    if (!st.ok()) return reject_frame(ctx, "bad_camera", "invalid camera info: " + st.message());
    valid_camera_ = camera;
  }
  const geometry::CameraIntrinsics& K = camera->intrinsics;
  PoseWithCovariance pose = *pose_in;
  Eigen::Matrix3d applied_offset_cov = Eigen::Matrix3d::Zero();
  if (const BiasEstimate* bias = ctx.get(kBias)) {
    if (!bias->offset.allFinite()) {
      return reject_frame(ctx, "bad_bias", "bias offset has a NaN/inf entry");
    }
    if (Status st = estimation::check_covariance(bias->covariance, "bias covariance"); !st.ok()) {
      return reject_frame(ctx, "bad_bias", st.message());
    }
    pose.pose.position -= bias->offset;  // true = reported - offset
    pose.covariance.topLeftCorner<3, 3>() += bias->covariance;
    applied_offset_cov = bias->covariance;
  }
  if ((det->image_width > 0 && det->image_width != K.width) ||
      (det->image_height > 0 && det->image_height != K.height)) {
    return reject_frame(ctx, "image_size_mismatch",
                        "detections are for a " + std::to_string(det->image_width) + "x" +
                            std::to_string(det->image_height) + " image but the camera is " +
                            std::to_string(K.width) + "x" + std::to_string(K.height));
  }
  geometry::ImageRect roi{det->roi.x, det->roi.y, det->roi.width, det->roi.height};
  if (det->roi.empty() || !std::isfinite(roi.x) || !std::isfinite(roi.y) || !std::isfinite(roi.width) ||
      !std::isfinite(roi.height)) {
    roi = geometry::ImageRect::whole_image(K.width, K.height);
  }

  // ---- boxes ---------------------------------------------------------------------------
  WorldMeasurements out;
  out.robot_id = robot_id_;
  out.robot_pose = pose;
  std::size_t candidates = 0;
  for (const Box& b : det->boxes) {
    if ((class_id_ >= 0 && b.class_id != class_id_) || !(b.score >= min_score_)) {
      if (std::isnan(b.score)) {
        ++candidates;
        reject_box("nan_score", "box score is NaN");
      } else {
        ++stats_.below_threshold;
      }
      continue;
    }
    ++candidates;
    const geometry::BoundingBox box{b.top, b.bottom, b.left, b.right};
    if (Status st = geometry::validate_box(box, K.width, K.height); !st.ok()) {
      const bool finite = std::isfinite(box.top) && std::isfinite(box.bottom) && std::isfinite(box.left) &&
                          std::isfinite(box.right);
      const char* cat = !finite                                                 ? "nan_box"
                        : !(box.bottom > box.top) || !(box.right > box.left) ? "zero_size_box"
                                                                                : "box_outside_image";
      reject_box(cat, st.message());
      continue;
    }
    const geometry::EdgeVariances var = geometry::edge_variances(box, roi, noise_);
    stats_.truncated_edges += int(var.top_truncated) + int(var.bottom_truncated) + int(var.left_truncated) +
                              int(var.right_truncated);
    auto m = geometry::box_to_world(box, var, K, camera->mount, pose, height_, options_);
    if (!m) {
      reject_box("no_solution", m.status().message());
      continue;
    }
    WorldMeasurement wmeas{m->z, m->Q, b.score, std::nullopt};
    if (attach_box_) {
      wmeas.box = geometry::BoxObservation{box, var, K, camera->mount, pose, height_, std::nullopt, applied_offset_cov};
    }
    out.measurements.push_back(std::move(wmeas));
  }
  if (candidates > 0 && out.measurements.empty()) {
    ++stats_.frames_rejected;
    return ctx.did_not_run("box_to_world: all " + std::to_string(candidates) +
                           " boxes rejected; last: " + stats_.last_reason);
  }
  stats_.published += out.measurements.size();
  Stamp s = ctx.stamp();
  if (robot_id_ != 0) s.robot_id = robot_id_;
  ctx.emit(kMeasurements, std::move(out), s);
  return OkStatus();
}

void BoxToWorldNode::close() {
  std::string reasons;
  for (const auto& [k, v] : stats_.reasons) reasons += " " + k + "=" + std::to_string(v);
  mcdt::logf(mcdt::LogLevel::kInfo,
               "%s: box_to_world: %llu frames (%llu rejected), %llu boxes, %llu published, %llu bad boxes, "
               "%llu below threshold, %llu truncated edges;%s\n",
               name_.c_str(), (unsigned long long)stats_.frames, (unsigned long long)stats_.frames_rejected,
               (unsigned long long)stats_.boxes, (unsigned long long)stats_.published,
               (unsigned long long)stats_.boxes_rejected, (unsigned long long)stats_.below_threshold,
               (unsigned long long)stats_.truncated_edges, reasons.empty() ? " no rejections" : reasons.c_str());
}

}  // namespace mcdt::nodes
