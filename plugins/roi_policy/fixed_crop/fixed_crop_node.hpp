#pragma once
// fixed_crop: a fixed crop of the image, whatever the track (e.g. the reference code's
// centred 4:3 fallback, for comparison).
//
// Ports: the same as active_roi, so it swaps in with `plugin: fixed_crop`.
//   in  track  (trigger)          mcdt.Track/1       only paces the output
//   in  pose   (latest)           mcdt.Pose/1        unused
//   in  camera (latest)           mcdt.CameraInfo/1  image size
//   in  bias   (latest, optional) mcdt.Bias/1        unused
//   out roi                       mcdt.Roi/1         origin kFixed
//
// The crop is height_fraction * image height tall, aspect * that wide, centred at
// (center_u, center_v) as fractions of the image, then moved inside the image; cut to
// the image only where it is larger than the image.
//
//   - name: roi
//     plugin: fixed_crop
//     params: {center_u: 0.5, center_v: 0.5, height_fraction: 1.0, aspect: 1.3333}
//     inputs: {track: tracker.track, pose: localization.pose, camera: camera.info}

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/node.hpp>

namespace mcdt::nodes {

class FixedCropNode : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Track> kTrack{"track"};
  static constexpr Input<PoseWithCovariance> kPose{"pose"};
  static constexpr Input<CameraInfo> kCamera{"camera"};
  static constexpr Input<BiasEstimate> kBias{"bias"};
  static constexpr Input<Detections> kDetections{"detections"};
  static constexpr Output<RegionOfInterest> kRoi{"roi"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;

 private:
  double center_u_ = 0.5, center_v_ = 0.5, height_fraction_ = 1.0, aspect_ = 4.0 / 3.0;
};

}  // namespace mcdt::nodes
