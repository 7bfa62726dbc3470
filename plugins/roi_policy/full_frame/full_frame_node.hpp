#pragma once
// full_frame: always the whole image (the paper's "No AS-ROI" ablation; the detector then
// downsamples the whole frame to its input).
//
// Ports: the same as active_roi, so the ablation is `plugin: full_frame`.
//   in  track  (trigger)          mcdt.Track/1       only paces the output
//   in  pose   (latest)           mcdt.Pose/1        unused
//   in  camera (latest)           mcdt.CameraInfo/1  image size
//   in  bias   (latest, optional) mcdt.Bias/1        unused
//   out roi                       mcdt.Roi/1         [0, width] x [0, height], origin kFullFrame
//
//   - name: roi
//     plugin: full_frame
//     inputs: {track: tracker.track, pose: localization.pose, camera: camera.info}

#include <cstdint>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/node.hpp>

namespace mcdt::nodes {

class FullFrameNode : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Track> kTrack{"track"};
  static constexpr Input<PoseWithCovariance> kPose{"pose"};
  static constexpr Input<CameraInfo> kCamera{"camera"};
  static constexpr Input<BiasEstimate> kBias{"bias"};
  static constexpr Input<Detections> kDetections{"detections"};
  static constexpr Output<RegionOfInterest> kRoi{"roi"};
  static NodeDescriptor describe();
  Status process(ProcessContext& ctx) override;
};

}  // namespace mcdt::nodes
