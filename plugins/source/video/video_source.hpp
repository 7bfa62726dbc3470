#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/frame.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/node.hpp>

namespace mcdt::vision {

/// One row of a pose log: file time (s) and the pose with its covariance.
struct PoseSample {
  double t = 0;
  PoseWithCovariance pose;
};

/// Reads a pose log CSV: `t,x,y,z,roll,pitch,yaw[,var_x,var_y,var_z,var_roll,var_pitch,var_yaw]`
/// (seconds of video time, metres ENU, radians; variances m^2 / rad^2), one row per line,
/// '#' comments and a non-numeric header line allowed, rows sorted by t.
Result<std::vector<PoseSample>> read_pose_log(const std::string& path);

/// Linear interpolation of the log at time t (angles the short way round); clamped at the
/// ends. The log must not be empty.
PoseWithCovariance interpolate_pose(const std::vector<PoseSample>& log, double t);

/// Reads a camera-info YAML: ROS camera_calibration style (image_width, image_height,
/// camera_matrix {rows, cols, data}, distortion_coefficients {data}) plus optional
/// `camera_id` and `mount: {pitch_down_deg, offset: [x, y, z]}` (default: the reference
/// mount, 45 deg down, [0.18, 0, -0.07] m).
Result<CameraInfo> read_camera_info(const std::string& path);

/// Frames from a video file or a camera through cv::VideoCapture, so recorded footage
/// runs through the same pipelines as the simulator.
///
/// Runs on its clock (set `tick_hz` on the node, >= the video's fps). With pace
/// `file_time` (default) frame k is due at first_tick + k / fps: a tick emits the newest
/// due frame and skips (counts) older ones, a tick with no due frame does not run; with
/// pace `tick` every tick emits the next frame. Each frame's stamp is {capture time = the
/// frame's due time, sequence = frame index, this robot's id}; the camera info and the
/// pose (if a log is given) go out with the same stamp.
///
///   - name: camera
///     plugin: video
///     tick_hz: 30
///     params: {path: /data/flight1.mp4, camera_info: /data/cam.yaml, pose_log: /data/poses.csv}
class VideoSource : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Output<Frame> kImage{"image"};
  static constexpr Output<CameraInfo> kCamera{"camera"};
  static constexpr Output<PoseWithCovariance> kPose{"pose"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  double fps() const { return fps_; }
  std::uint64_t frames_emitted() const { return emitted_; }
  std::uint64_t frames_skipped() const { return skipped_; }

 private:
  Status reopen();
  cv::VideoCapture cap_;
  std::string path_;
  double fps_ = 30;
  bool pace_ticks_ = false, loop_ = false;
  std::int64_t max_frames_ = 0;
  double start_s_ = 0;
  std::optional<TimeNs> t0_;
  std::int64_t next_index_ = 0;  ///< index of the next frame to read from the capture
  std::uint64_t emitted_ = 0, skipped_ = 0;
  std::optional<CameraInfo> camera_;
  double hfov_deg_ = 60;
  std::string camera_id_;
  std::vector<PoseSample> poses_;
};

}  // namespace mcdt::vision
