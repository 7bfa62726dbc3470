#include "video_writer_node.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <mcdt/estimation/covariance.hpp>
#include <mcdt/geometry/back_projection.hpp>
#include <mcdt/log.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/vision/encoding.hpp>

namespace fs = std::filesystem;

namespace mcdt::nodes {

namespace {

constexpr std::size_t kMaxPending = 256;           // frames waiting per robot
constexpr TimeNs kTrackKeep = 10 * kNsPerSecond;   // track history per robot
constexpr TimeNs kPoseTolerance = 200'000'000;     // nearest pose at most 0.2 s off

TrackState state_of(const Track& t) {
  if (t.initialized) return TrackState::kConfirmed;
  return t.last_update > 0 ? TrackState::kTentative : TrackState::kSearch;
}

const Track* nearest_track(const std::deque<Track>& tracks, TimeNs t) {
  const Track* best = nullptr;
  for (const Track& k : tracks)
    if (!best || std::llabs(k.time - t) < std::llabs(best->time - t)) best = &k;
  return best;
}

}  // namespace

NodeDescriptor VideoWriterNode::describe() {
  return NodeDescriptor("video_writer", NodeKind::kSink,
                        "Writes each robot's frames annotated with ROI, boxes and scores, the track's projected "
                        "k-sigma ellipse and a status line, to <path>/robot<id>.avi (MJPG) or numbered PNGs.")
      .input(kImage, "frames of one robot or (fan-in, policy: queue) of several (trigger)")
      .optional_input(kDetections, "the detectors' outputs, matched to frames by capture time (queue)")
      .optional_input(kTrack, "the robots' fused tracks (queue)")
      .optional_input(kPose, "the robots' self-poses, to project the track (queue)")
      .optional_input(kCamera, "the intrinsics and mount the frames were taken with (queue)")
      .optional_input(kBias, "the robots' self-position offsets; the pose used is position - offset")
      .param(ParamSpec::String("path").def("video")
          .doc("output folder (created); files robot<id>.avi or robot<id>/*.png"))
      .param(ParamSpec::String("format").def("avi").one_of({"avi", "png"})
          .doc("avi: MJPG video; png: numbered PNG files"))
      .param(ParamSpec::Double("fps").def(10.0).range(0.1, 1000.0).doc("frame rate written into the video, Hz"))
      .param(ParamSpec::Double("scale").def(1.0).range(0.05, 4.0).doc("output size as a fraction of the frame size"))
      .param(ParamSpec::Double("k_sigma").def(3.0).range(0.1, 20.0)
          .doc("the track ellipse's size in standard deviations"))
      .param(ParamSpec::Double("max_delay_ms").def(2000.0).range(0.0, 1e7)
          .doc("a frame waits this long for its detections before it is drawn as skipped, ms"))
      .param(ParamSpec::Int("every_n").def(1).range(1, 1e6).doc("write every n-th frame of each robot"))
      .param(ParamSpec::Int("max_frames").def(0).range(0, 1e9)
          .doc("write at most this many frames per robot (0: no limit)"));
}

Status VideoWriterNode::open(const Params& p, const NodeContext&) {
  path_ = p.get<std::string>("path");
  if (path_.empty()) return InvalidArgument("video_writer: parameter 'path' is empty: name an output folder");
  std::error_code ec;
  fs::create_directories(path_, ec);
  if (ec || !fs::is_directory(path_)) {
    return InvalidArgument("video_writer: parameter 'path': cannot create folder '" + path_ +
                           "': " + (ec ? ec.message() : "a file of that name exists"));
  }
  format_ = p.get<std::string>("format") == "png" ? VideoFormat::kPng : VideoFormat::kAvi;
  fps_ = p.get<double>("fps");
  scale_ = p.get<double>("scale");
  k_sigma_ = p.get<double>("k_sigma");
  max_delay_ = from_millis(p.get<double>("max_delay_ms"));
  every_n_ = p.get<std::int64_t>("every_n");
  max_frames_ = p.get<std::int64_t>("max_frames");
  robots_.clear();
  last_.reset();
  return OkStatus();
}

void VideoWriterNode::store(const Packet& p, const std::string& port) {
  Robot& r = robots_[p.stamp().robot_id];
  // A port left at policy `latest` shows its packet again on every run: take it once.
  auto seen = r.last_stamp.find(port);
  if (seen != r.last_stamp.end() && seen->second == p.stamp()) return;
  r.last_stamp[port] = p.stamp();
  if (port == kImage.name()) {
    if (r.pending.size() >= kMaxPending) r.pending.pop_front();  // flushed below first: only a stuck clock gets here
    r.pending.push_back(p);
  } else if (port == kDetections.name()) {
    r.detections.push_back(p);
  } else if (const auto* t = p.get<Track>()) {
    r.tracks.push_back(*t);
    while (!r.tracks.empty() && r.tracks.front().time < t->time - kTrackKeep) r.tracks.pop_front();
  } else if (const auto* pose = p.get<PoseWithCovariance>()) {
    r.poses.add(p.stamp().capture_time, *pose);
  } else if (const auto* cam = p.get<CameraInfo>()) {
    r.camera = *cam;
  } else if (const auto* b = p.get<BiasEstimate>()) {
    r.bias = *b;
  }
}

Status VideoWriterNode::process(ProcessContext& ctx) {
  for (std::string_view port :
       {kImage.name(), kDetections.name(), kTrack.name(), kPose.name(), kCamera.name(), kBias.name()})
    if (const Packet p = ctx.input(port)) store(p, std::string(port));
  for (auto& [id, r] : robots_) MCDT_RETURN_IF_ERROR(flush(id, r, ctx.now(), false));
  return OkStatus();
}

Status VideoWriterNode::flush(std::uint32_t robot_id, Robot& r, TimeNs now, bool all) {
  while (!r.pending.empty()) {
    const TimeNs capture = r.pending.front().stamp().capture_time;
    // Detections come in capture order: those older than the oldest waiting frame
    // belong to frames this node never got.
    while (!r.detections.empty() && r.detections.front().stamp().capture_time < capture) r.detections.pop_front();
    const Detections* d = nullptr;
    bool decided = all || now - capture > max_delay_;
    if (!r.detections.empty()) {
      decided = true;  // a detection of this frame, or of a later one: this one was skipped
      if (r.detections.front().stamp().capture_time == capture) d = r.detections.front().get<Detections>();
    }
    if (!decided) break;
    const Packet frame = r.pending.front();
    r.pending.pop_front();
    MCDT_RETURN_IF_ERROR(write_frame(robot_id, r, frame, d));
    if (d) r.detections.pop_front();
  }
  return OkStatus();
}

Status VideoWriterNode::write_frame(std::uint32_t robot_id, Robot& r, const Packet& packet, const Detections* d) {
  const std::uint64_t index = r.received++;
  if (index % std::uint64_t(every_n_) != 0) return OkStatus();
  if (max_frames_ > 0 && r.output && r.output->frames() >= std::uint64_t(max_frames_)) return OkStatus();
  const Frame* frame = packet.get<Frame>();
  if (!frame || frame->image.empty()) return OkStatus();
  cv::Mat bgr;
  if (Status st = vision::to_bgr8(frame->image, frame->encoding, bgr); !st.ok())
    return st.with_context("video_writer: robot " + std::to_string(robot_id));
  if (!r.output) {
    const std::string stem = (fs::path(path_) / ("robot" + std::to_string(robot_id))).string();
    r.output = std::make_unique<VideoOutput>(stem, format_, fps_);
  }
  last_ = annotate(robot_id, r, packet.stamp().capture_time, d);
  return r.output->write(annotate_frame(bgr, *last_, scale_));
}

FrameAnnotation VideoWriterNode::annotate(std::uint32_t robot_id, const Robot& r, TimeNs capture,
                                          const Detections* d) const {
  FrameAnnotation a;
  a.time_s = seconds(capture);
  a.robot_id = robot_id;
  if (d) a.detections = *d;
  const Track* t = nearest_track(r.tracks, capture);
  if (!t) return a;
  a.track_state = state_of(*t);
  auto noted = [&a](std::string why) {
    a.track_note = std::move(why);
    return a;
  };
  if (a.track_state == TrackState::kSearch) return a;
  if (!r.camera) return noted("no camera info");
  auto pose = r.poses.at(capture, kPoseTolerance);
  if (!pose) return noted("no pose near the frame");
  if (r.bias && r.bias->offset.allFinite() && estimation::check_covariance(r.bias->covariance, "bias").ok()) {
    pose->pose.position -= r.bias->offset;
    pose->covariance.topLeftCorner<3, 3>() += r.bias->covariance;
  }
  auto px = geometry::back_project(r.camera->intrinsics, *pose, r.camera->mount, t->state.head<3>(),
                                   t->covariance.topLeftCorner<3, 3>());
  if (!px) return noted("not in front of the camera");
  auto e = estimation::covariance_ellipse(px->mean, px->covariance, k_sigma_);
  if (!e) return noted(e.status().message());
  a.track_ellipse = *e;
  return a;
}

void VideoWriterNode::close() {
  for (auto& [id, r] : robots_) {
    if (Status st = flush(id, r, 0, true); !st.ok()) mcdt::logf(mcdt::LogLevel::kWarning, "%s\n", st.message().c_str());
    if (!r.output) continue;
    r.output->close();
    mcdt::logf(mcdt::LogLevel::kInfo, "video_writer: robot %u: %llu frames to %s\n", id,
               (unsigned long long)r.output->frames(), r.output->target().c_str());
  }
}

std::map<std::uint32_t, std::uint64_t> VideoWriterNode::frames_written() const {
  std::map<std::uint32_t, std::uint64_t> n;
  for (const auto& [id, r] : robots_) n[id] = r.output ? r.output->frames() : 0;
  return n;
}

}  // namespace mcdt::nodes
