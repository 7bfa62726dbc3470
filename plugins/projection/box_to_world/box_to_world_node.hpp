#pragma once
// box_to_world: person boxes of one frame -> world measurements (z, Q), one per box.
//
// Ports
//   in  detections (trigger)          mcdt.Detections/1   boxes in full-image pixels + the ROI
//   in  pose       (queue or latest)  mcdt.Pose/1         the robot's self-pose with covariance
//   in  camera     (latest)           mcdt.CameraInfo/1   intrinsics and mount
//   in  bias       (latest, optional) mcdt.Bias/1         self-position offset (SPBC); feedback edge
//   out measurements                  mcdt.WorldMeasurements/1, stamp of the detections
//
// Poses are kept in a short history and each frame is projected with the pose at its
// capture time (a detection is published a detector period after its frame): wire
// `pose` with `policy: queue` so every pose reaches the history; with `latest` only the
// pose present at each detection is buffered, and the nearest one is used.
//
// Every box that passes the checks becomes one measurement (the tracker makes the
// nearest-neighbour choice); the math is geometry::edge_variances + geometry::box_to_world.
// With a bias, the pose used is  position - offset,  covariance + offset covariance on
// the position block (true = reported - offset); WorldMeasurements::robot_pose is that
// corrected pose.
//
// With `attach_box: true` (default) each measurement also carries its box, edge
// variances, camera, corrected pose and height prior (WorldMeasurement::box), so trackers
// and spbc with `update_space: image` can update where the detector noise is Gaussian.
//
// Bad input is never published: a bad box (NaN, zero size, outside the image, no
// solution) is dropped with its reason and counted; a bad or missing pose / camera /
// bias rejects the whole frame (did_not_run with the reason, counted). An empty box
// list publishes an empty measurement list (ran, found nothing); a frame whose boxes
// were all rejected publishes nothing (did_not_run).
//
//   - name: project
//     plugin: box_to_world
//     params: {person_height_mean: 1.69, person_height_stddev: 0.1}
//     inputs:
//       detections: detector.detections
//       pose: {from: localization.pose, policy: queue, size: 64}
//       camera: camera.info
//       bias: {from: spbc.bias, feedback: true, policy: latest}

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <mcdt/descriptor.hpp>
#include <mcdt/geometry/box_measurement.hpp>
#include <mcdt/geometry/pose_history.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/node.hpp>

namespace mcdt::nodes {

class BoxToWorldNode : public Node {
 public:
  struct Stats {
    std::uint64_t frames = 0;            ///< detection messages seen
    std::uint64_t frames_rejected = 0;   ///< whole frame rejected (pose/camera/bias/all boxes)
    std::uint64_t boxes = 0;             ///< boxes seen
    std::uint64_t below_threshold = 0;   ///< skipped by min_score / class_id (not an error)
    std::uint64_t published = 0;         ///< measurements published
    std::uint64_t boxes_rejected = 0;    ///< bad boxes (sum of the reasons below)
    std::uint64_t truncated_edges = 0;   ///< edges given the truncation variance
    std::map<std::string, std::uint64_t> reasons;  ///< rejection category -> count
    std::string last_reason;             ///< the latest rejection, in full
  };

  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Detections> kDetections{"detections"};
  static constexpr Input<PoseWithCovariance> kPose{"pose"};
  static constexpr Input<CameraInfo> kCamera{"camera"};
  static constexpr Input<BiasEstimate> kBias{"bias"};
  static constexpr Output<WorldMeasurements> kMeasurements{"measurements"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  const Stats& stats() const { return stats_; }

 private:
  Status reject_frame(ProcessContext& ctx, const std::string& category, const std::string& why);
  void reject_box(const std::string& category, const std::string& why);

  std::string name_;
  std::uint32_t robot_id_ = 0;
  geometry::PersonHeightPrior height_;
  bool attach_box_ = true;
  geometry::EdgeNoiseModel noise_;
  geometry::BoxToWorldOptions options_;
  double min_score_ = 0;
  int class_id_ = -1;
  // The last camera that passed CameraIntrinsics::validate() (checked once per packet).
  std::shared_ptr<const CameraInfo> valid_camera_;
  geometry::PoseHistory poses_;
  std::shared_ptr<const PoseWithCovariance> last_pose_;
  std::string bad_pose_;  ///< why the newest pose was refused ("" when it was fine)
  TimeNs max_pose_gap_ = 0;
  Stats stats_;
};

}  // namespace mcdt::nodes
