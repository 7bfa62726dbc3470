#pragma once

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/roi_set.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/node.hpp>
#include <mcdt/vision/tiling.hpp>

namespace mcdt::vision {

/// Exhaustive search at native resolution, the baseline active ROIs are compared with (as
/// in SAHI): the image is covered by tiles the size of the detector input (default
/// 300x300, so the detector sees native pixels), neighbours overlapping by `overlap`
/// (0.2), plus optionally the whole frame (downsampled) so persons larger than a tile are
/// found too. The detector runs once per region and merges all boxes by NMS
/// (DetectorNode's `rois` port).
///
/// Ports as the other ROI policies: runs on each `track` (its content is not used: the
/// search does not depend on it), image size from `camera` (or the image_width /
/// image_height parameters). Emits the tile set on `rois` and the whole frame on `roi`.
///
///   - name: roi
///     plugin: tiled
///     params: {tile_width: 300, tile_height: 300, overlap: 0.2, full_frame_pass: true}
///     inputs:
///       track: tracker.track
///       camera: {from: world/sim.camera, accept: own}
///   # detector: rois: {from: roi.rois, feedback: true}
class TiledRoiNode : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Track> kTrack{"track"};
  static constexpr Input<PoseWithCovariance> kPose{"pose"};
  static constexpr Input<CameraInfo> kCamera{"camera"};
  static constexpr Output<RegionsOfInterest> kRois{"rois"};
  static constexpr Output<RegionOfInterest> kRoi{"roi"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;

 private:
  TilingOptions tiling_;
  bool full_frame_ = true;
  int fixed_w_ = 0, fixed_h_ = 0;
};

}  // namespace mcdt::vision
