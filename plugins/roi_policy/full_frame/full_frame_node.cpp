#include "full_frame_node.hpp"

#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/track.hpp>

namespace mcdt::nodes {

NodeDescriptor FullFrameNode::describe() {
  return NodeDescriptor("full_frame", NodeKind::kRoiPolicy,
                        "ROI policy that always returns the whole image (No AS-ROI ablation).")
      .input<Track>("track", "paces the output (trigger); its content is not used")
      .input<PoseWithCovariance>("pose", "unused (same ports as active_roi)")
      .input<CameraInfo>("camera", "image size (latest)")
      .optional_input<BiasEstimate>("bias", "unused (same ports as active_roi)")
      .optional_input<Detections>("detections", "unused (same ports as active_roi)")
      .output<RegionOfInterest>("roi", "the whole image, origin kFullFrame");
}

Status FullFrameNode::process(ProcessContext& ctx) {
  const CameraInfo* cam = ctx.get<CameraInfo>("camera");
  if (!cam) return ctx.did_not_run("full_frame: no camera info yet on 'camera': the image size is unknown");
  if (!(cam->intrinsics.width > 0 && cam->intrinsics.height > 0)) {
    return ctx.did_not_run("full_frame: camera info has no image size (width/height <= 0)");
  }
  ctx.emit("roi", RegionOfInterest{0, 0, double(cam->intrinsics.width), double(cam->intrinsics.height),
                                   RegionOfInterest::Origin::kFullFrame});
  return OkStatus();
}

}  // namespace mcdt::nodes
