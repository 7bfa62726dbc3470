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
      .input(kTrack, "paces the output (trigger); its content is not used")
      .input(kPose, "unused (same ports as active_roi)")
      .input(kCamera, "image size (latest)")
      .optional_input(kBias, "unused (same ports as active_roi)")
      .optional_input(kDetections, "unused (same ports as active_roi)")
      .output(kRoi, "the whole image, origin kFullFrame");
}

Status FullFrameNode::process(ProcessContext& ctx) {
  const CameraInfo* cam = ctx.get(kCamera);
  if (!cam) return ctx.did_not_run("full_frame: no camera info yet on 'camera': the image size is unknown");
  if (!(cam->intrinsics.width > 0 && cam->intrinsics.height > 0)) {
    return ctx.did_not_run("full_frame: camera info has no image size (width/height <= 0)");
  }
  ctx.emit(kRoi, RegionOfInterest{0, 0, double(cam->intrinsics.width), double(cam->intrinsics.height),
                                   RegionOfInterest::Origin::kFullFrame});
  return OkStatus();
}

}  // namespace mcdt::nodes
