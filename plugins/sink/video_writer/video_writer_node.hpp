#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <mcdt/descriptor.hpp>
#include <mcdt/geometry/pose_history.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/frame.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/node.hpp>
#include <mcdt/packet.hpp>

#include "frame_annotator.hpp"
#include "video_output.hpp"

namespace mcdt::nodes {

/// Writes, per robot, the frames it receives annotated with what that robot's pipeline
/// made of them (frame_annotator.hpp) to <path>/robot<id>.avi (MJPG) or to numbered PNGs
/// in <path>/robot<id>/. Works inside one robot's pipeline or as a world node with
/// fan-in inputs (`*/camera.image`): everything is keyed by stamp.robot_id.
///
/// A frame waits until its Detections (same capture time) arrive, a later frame's
/// Detections show the detector skipped it, or `max_delay_ms` of the clock passed; then
/// it is drawn with the track nearest its capture time, projected with the robot's pose
/// at capture time (minus the bias estimate, as active_roi does).
///
///   - name: video
///     plugin: video_writer
///     params: {path: video, format: avi, fps: 10, scale: 0.5}
///     inputs:
///       image: {from: "*/camera.image", policy: queue, size: 64}
///       detections: {from: "*/detector.detections", policy: queue, size: 64}
///       track: {from: "*/tracker.track", policy: queue, size: 256}
///       pose: {from: sim.pose, policy: queue, size: 256}
///       camera: {from: "*/camera.camera_out", policy: queue, size: 8}
///       bias: {from: "*/bias.bias", policy: queue, size: 64}
class VideoWriterNode : public Node {
 public:
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  /// Frames written per robot id (tests).
  std::map<std::uint32_t, std::uint64_t> frames_written() const;
  /// The annotation of the last frame written (tests).
  const std::optional<FrameAnnotation>& last_annotation() const { return last_; }

 private:
  struct Robot {
    std::deque<Packet> pending;  ///< frames waiting for their detections, capture order
    std::deque<Packet> detections;
    std::deque<Track> tracks;
    geometry::PoseHistory poses{10 * kNsPerSecond};
    std::optional<CameraInfo> camera;
    std::optional<BiasEstimate> bias;
    std::unique_ptr<VideoOutput> output;
    std::uint64_t received = 0;
    std::map<std::string, Stamp> last_stamp;  ///< per port: the packet taken last
  };

  void store(const Packet& p, const std::string& port);
  Status flush(std::uint32_t robot_id, Robot& r, TimeNs now, bool all);
  Status write_frame(std::uint32_t robot_id, Robot& r, const Packet& frame, const Detections* detections);
  FrameAnnotation annotate(std::uint32_t robot_id, const Robot& r, TimeNs capture, const Detections* d) const;

  std::string path_;
  VideoFormat format_ = VideoFormat::kAvi;
  double fps_ = 10, scale_ = 1, k_sigma_ = 3;
  TimeNs max_delay_ = 0;
  std::int64_t every_n_ = 1, max_frames_ = 0;
  std::map<std::uint32_t, Robot> robots_;
  std::optional<FrameAnnotation> last_;
};

}  // namespace mcdt::nodes
