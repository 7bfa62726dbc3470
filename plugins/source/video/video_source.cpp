#include "video_source.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include <mcdt/messages/frame.hpp>

namespace mcdt::vision {

Result<std::vector<PoseSample>> read_pose_log(const std::string& path) {
  std::ifstream f(path);
  if (!f) return NotFound("pose log '" + path + "' cannot be opened (parameter `pose_log`)");
  std::vector<PoseSample> out;
  std::string line;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    bool numeric = true;
    while (std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(cell, &used));
      } catch (...) {
        numeric = false;
        break;
      }
    }
    if (!numeric) {
      if (out.empty() && lineno == 1) continue;  // header
      return InvalidArgument("pose log '" + path + "' line " + std::to_string(lineno) + ": not a number in '" + line + "'");
    }
    if (v.size() != 7 && v.size() != 13)
      return InvalidArgument("pose log '" + path + "' line " + std::to_string(lineno) + ": " + std::to_string(v.size()) +
                             " columns, expected 7 (t,x,y,z,roll,pitch,yaw) or 13 (+ six variances)");
    PoseSample s;
    s.t = v[0];
    s.pose.pose.position = {v[1], v[2], v[3]};
    s.pose.pose.rpy = {v[4], v[5], v[6]};
    if (v.size() == 13)
      for (int i = 0; i < 6; ++i) s.pose.covariance(i, i) = v[7 + i];
    if (!out.empty() && s.t < out.back().t)
      return InvalidArgument("pose log '" + path + "' line " + std::to_string(lineno) + ": time goes backwards");
    out.push_back(s);
  }
  if (out.empty()) return InvalidArgument("pose log '" + path + "' has no rows");
  return out;
}

PoseWithCovariance interpolate_pose(const std::vector<PoseSample>& log, double t) {
  if (t <= log.front().t) return log.front().pose;
  if (t >= log.back().t) return log.back().pose;
  std::size_t i = 1;
  while (log[i].t < t) ++i;
  const PoseSample &a = log[i - 1], &b = log[i];
  const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  PoseWithCovariance p;
  p.pose.position = a.pose.pose.position + u * (b.pose.pose.position - a.pose.pose.position);
  for (int k = 0; k < 3; ++k) {
    const double d = std::remainder(b.pose.pose.rpy[k] - a.pose.pose.rpy[k], 2 * M_PI);
    p.pose.rpy[k] = std::remainder(a.pose.pose.rpy[k] + u * d, 2 * M_PI);
  }
  p.covariance = a.pose.covariance + u * (b.pose.covariance - a.pose.covariance);
  return p;
}

Result<CameraInfo> read_camera_info(const std::string& path) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    return NotFound("camera info '" + path + "' cannot be read (parameter `camera_info`): " + e.what());
  }
  try {
    CameraInfo c;
    c.camera_id = y["camera_id"] ? y["camera_id"].as<std::string>() : (y["camera_name"] ? y["camera_name"].as<std::string>() : "");
    auto& K = c.intrinsics;
    K.width = y["image_width"].as<int>();
    K.height = y["image_height"].as<int>();
    const auto km = y["camera_matrix"]["data"].as<std::vector<double>>();
    if (km.size() != 9) return InvalidArgument("camera info '" + path + "': camera_matrix.data needs 9 numbers");
    K.fx = km[0], K.cx = km[2], K.fy = km[4], K.cy = km[5];
    if (y["distortion_coefficients"]) {
      const auto d = y["distortion_coefficients"]["data"].as<std::vector<double>>();
      double* dst[5] = {&K.k1, &K.k2, &K.p1, &K.p2, &K.k3};
      for (std::size_t i = 0; i < d.size() && i < 5; ++i) *dst[i] = d[i];
    }
    c.mount = geometry::CameraMount::reference();
    if (auto m = y["mount"]) {
      const double pitch = m["pitch_down_deg"] ? m["pitch_down_deg"].as<double>() : 45.0;
      Eigen::Vector3d off(0.18, 0, -0.07);
      if (m["offset"]) {
        const auto o = m["offset"].as<std::vector<double>>();
        if (o.size() != 3) return InvalidArgument("camera info '" + path + "': mount.offset needs 3 numbers");
        off = {o[0], o[1], o[2]};
      }
      c.mount = geometry::CameraMount::pitched_down(pitch * M_PI / 180.0, off);
    }
    if (auto st = K.validate(); !st.ok()) return st.with_context("camera info '" + path + "'");
    return c;
  } catch (const std::exception& e) {
    return InvalidArgument("camera info '" + path +
                           "': expected image_width, image_height, camera_matrix {data: [9 numbers]} "
                           "(ROS camera_calibration YAML): " + e.what());
  }
}

NodeDescriptor VideoSource::describe() {
  auto str = [](const char* n, const char* def, std::vector<std::string> ch, const char* doc) {
    return ParamSpec::String(n).def(std::string(def)).one_of(std::move(ch)).doc(doc);
  };
  return NodeDescriptor("video", NodeKind::kSource,
                        "Frames from a video file or camera (cv::VideoCapture), with camera info and an "
                        "optional pose log; set tick_hz on the node.")
      .output(kImage, "the frame (bgr8), stamped with its capture time and index")
      .output(kCamera, "camera info, with each frame")
      .output(kPose, "the pose log interpolated at the frame time (only with pose_log)")
      .param(ParamSpec::String("path").doc("video file, or `camera:N` for capture device N (required)"))
      .param(ParamSpec::Double("fps").def(0.0).range(0.0, 1000.0)
          .doc("frame rate, Hz (0: the file's; 30 when the file does not say)"))
      .param(str("pace", "file_time", {"file_time", "tick"},
                 "file_time: emit frames when due by their time (drop when ticks are slow); tick: one frame per tick"))
      .param(ParamSpec::Double("start_s").def(0.0).range(0.0, 1e7).doc("skip this many seconds of video"))
      .param(ParamSpec::Int("max_frames").def(0).range(0.0, 1e12)
          .doc("end of stream after this many frames (0: end of the file)"))
      .param(ParamSpec::Bool("loop").def(false).doc("restart at the end of the file"))
      .param(str("camera_info", "", {}, "camera-info YAML (ROS camera_calibration style); empty: from hfov_deg"))
      .param(ParamSpec::Double("hfov_deg").def(60.0).range(1.0, 179.0)
          .doc("horizontal field of view when no camera_info is given (ideal pinhole, reference mount)"))
      .param(str("camera_id", "", {}, "camera id written on frames (default: the camera info's, else the node name)"))
      .param(str("pose_log", "", {}, "pose log CSV t,x,y,z,roll,pitch,yaw[,6 variances] in video time; empty: none"));
}

Status VideoSource::reopen() {
  cap_.release();
  bool ok = false;
  if (path_.rfind("camera:", 0) == 0) {
    ok = cap_.open(std::stoi(path_.substr(7)));
  } else {
    std::ifstream probe(path_, std::ios::binary);
    if (!probe) return NotFound("video '" + path_ + "' (parameter `path`) does not exist or cannot be read");
    ok = cap_.open(path_);
  }
  if (!ok || !cap_.isOpened())
    return InvalidArgument("cv::VideoCapture cannot open '" + path_ +
                           "': not a video format this OpenCV build decodes (backend FFMPEG/GStreamer), or no such camera");
  return OkStatus();
}

Status VideoSource::open(const Params& p, const NodeContext& ctx) {
  path_ = p.get<std::string>("path");
  MCDT_RETURN_IF_ERROR(reopen());
  fps_ = p.get<double>("fps");
  if (fps_ <= 0) {
    const double f = cap_.get(cv::CAP_PROP_FPS);
    fps_ = (std::isfinite(f) && f > 0 && f < 1000) ? f : 30.0;
  }
  pace_ticks_ = p.get<std::string>("pace") == "tick";
  loop_ = p.get<bool>("loop");
  max_frames_ = p.get<std::int64_t>("max_frames");
  start_s_ = p.get<double>("start_s");
  if (start_s_ > 0) {
    const auto skip = static_cast<std::int64_t>(std::lround(start_s_ * fps_));
    for (std::int64_t i = 0; i < skip && cap_.grab(); ++i) ++next_index_;
  }
  hfov_deg_ = p.get<double>("hfov_deg");
  camera_id_ = p.get<std::string>("camera_id");
  const std::string ci = p.get<std::string>("camera_info");
  if (!ci.empty()) {
    auto c = read_camera_info(ci);
    if (!c) return c.status();
    camera_ = *c;
  }
  if (camera_id_.empty()) camera_id_ = camera_ && !camera_->camera_id.empty() ? camera_->camera_id : ctx.node_name;
  const std::string pl = p.get<std::string>("pose_log");
  if (!pl.empty()) {
    auto log = read_pose_log(pl);
    if (!log) return log.status();
    poses_ = std::move(*log);
  }
  t0_.reset();
  emitted_ = skipped_ = 0;
  return OkStatus();
}

Status VideoSource::process(ProcessContext& ctx) {
  if (!ctx.is_tick()) return ctx.did_not_run("video only runs on its clock (set tick_hz)");
  if (max_frames_ > 0 && std::int64_t(emitted_) >= max_frames_) {
    ctx.end_of_stream();
    return ctx.did_not_run("max_frames reached");
  }
  const TimeNs now = ctx.now();
  if (!t0_) t0_ = now;
  const std::int64_t first = static_cast<std::int64_t>(std::lround(start_s_ * fps_));
  // The frame index this tick should show.
  std::int64_t want = next_index_;
  if (!pace_ticks_) {
    want = first + static_cast<std::int64_t>(std::floor(seconds(now - *t0_) * fps_ + 1e-6));
    if (want < next_index_) return ctx.did_not_run("no new frame due yet");
  }
  cv::Mat img;
  while (true) {
    while (next_index_ < want) {  // frames that fell behind: skip without decoding
      if (!cap_.grab()) break;
      ++next_index_;
      ++skipped_;
    }
    if (next_index_ >= want && cap_.read(img) && !img.empty()) break;
    if (!loop_ || next_index_ == first) {
      ctx.end_of_stream();
      return ctx.did_not_run("end of video");
    }
    // Loop: restart the file, keep the time base running.
    MCDT_RETURN_IF_ERROR(reopen());
    const std::int64_t len = next_index_ - first;
    for (std::int64_t i = 0; i < first && cap_.grab(); ++i) {}
    next_index_ = first;
    *t0_ += from_seconds(len / fps_);
    want = pace_ticks_ ? first : first + static_cast<std::int64_t>(std::floor(seconds(now - *t0_) * fps_ + 1e-6));
  }
  const std::int64_t index = next_index_++;
  if (img.type() == CV_8UC1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
  Stamp st;
  st.robot_id = ctx.stamp().robot_id;
  st.sequence = std::uint64_t(index);
  st.capture_time = pace_ticks_ ? now : *t0_ + from_seconds(double(index - first) / fps_);
  const double file_t = double(index) / fps_;

  if (!camera_) {
    CameraInfo c;
    c.camera_id = camera_id_;
    auto& K = c.intrinsics;
    K.width = img.cols;
    K.height = img.rows;
    K.fx = K.fy = 0.5 * img.cols / std::tan(0.5 * hfov_deg_ * M_PI / 180.0);
    K.cx = 0.5 * img.cols - 0.5;
    K.cy = 0.5 * img.rows - 0.5;
    c.mount = geometry::CameraMount::reference();
    camera_ = c;
  }
  ctx.emit(kImage, Frame{img, "bgr8", camera_id_}, st);
  ctx.emit(kCamera, *camera_, st);
  if (!poses_.empty()) ctx.emit(kPose, interpolate_pose(poses_, file_t), st);
  ++emitted_;
  if (max_frames_ > 0 && std::int64_t(emitted_) >= max_frames_) ctx.end_of_stream();
  return OkStatus();
}

void VideoSource::close() { cap_.release(); }

}  // namespace mcdt::vision
