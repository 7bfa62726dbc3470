#include "fixed_crop_node.hpp"

#include <algorithm>

#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/track.hpp>

namespace mcdt::nodes {

namespace {


/// [lo, lo + len) moved inside [0, size]; cut to [0, size] when longer.
void place(double& lo, double& len, double size) {
  if (len >= size) {
    lo = 0;
    len = size;
    return;
  }
  lo = std::clamp(lo, 0.0, size - len);
}

}  // namespace

NodeDescriptor FixedCropNode::describe() {
  return NodeDescriptor("fixed_crop", NodeKind::kRoiPolicy,
                        "ROI policy that always returns the same crop of the image, kept inside the image.")
      .input(kTrack, "paces the output (trigger); its content is not used")
      .input(kPose, "unused (same ports as active_roi)")
      .input(kCamera, "image size (latest)")
      .optional_input(kBias, "unused (same ports as active_roi)")
      .optional_input(kDetections, "unused (same ports as active_roi)")
      .output(kRoi, "the crop, origin kFixed")
      .param(ParamSpec::Double("center_u").def(0.5).range(0.0, 1.0)
          .doc("crop centre column as a fraction of the image width"))
      .param(ParamSpec::Double("center_v").def(0.5).range(0.0, 1.0)
          .doc("crop centre row as a fraction of the image height"))
      .param(ParamSpec::Double("height_fraction").def(1.0).range(0.01, 1.0)
          .doc("crop height as a fraction of the image height"))
      .param(ParamSpec::Double("aspect").def(4.0 / 3.0).range(0.1, 10.0).doc("crop width : height"));
}

Status FixedCropNode::open(const Params& p, const NodeContext&) {
  center_u_ = p.get<double>("center_u");
  center_v_ = p.get<double>("center_v");
  height_fraction_ = p.get<double>("height_fraction");
  aspect_ = p.get<double>("aspect");
  return OkStatus();
}

Status FixedCropNode::process(ProcessContext& ctx) {
  const CameraInfo* cam = ctx.get(kCamera);
  if (!cam) return ctx.did_not_run("fixed_crop: no camera info yet on 'camera': the image size is unknown");
  const double W = cam->intrinsics.width, H = cam->intrinsics.height;
  if (!(W > 0 && H > 0)) return ctx.did_not_run("fixed_crop: camera info has no image size (width/height <= 0)");
  double h = height_fraction_ * H, w = aspect_ * h;
  double x = center_u_ * W - 0.5 * w, y = center_v_ * H - 0.5 * h;
  place(x, w, W);
  place(y, h, H);
  ctx.emit(kRoi, RegionOfInterest{x, y, w, h, RegionOfInterest::Origin::kFixed});
  return OkStatus();
}

}  // namespace mcdt::nodes
