#include "tiled_roi.hpp"

#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/roi_set.hpp>
#include <mcdt/messages/track.hpp>

namespace mcdt::vision {

NodeDescriptor TiledRoiNode::describe() {
  return NodeDescriptor("tiled", NodeKind::kRoiPolicy,
                        "Exhaustive tiling at native resolution (tile = detector input, overlap 0.2, optional "
                        "whole-frame pass): the exhaustive-search baseline.")
      .input(kTrack, "runs the policy (content unused)")
      .optional_input(kPose, "unused; accepted so the policy is a drop-in replacement")
      .optional_input(kCamera, "image size (intrinsics.width / height)")
      .output(kRois, "the tiles (and the whole frame when full_frame_pass)")
      .output(kRoi, "the whole frame (for single-ROI consumers)")
      .param(ParamSpec::Int("tile_width").def(300).range(16.0, 16384.0)
          .doc("tile width, px: the detector's input width, so tiles are seen at native resolution"))
      .param(ParamSpec::Int("tile_height").def(300).range(16.0, 16384.0).doc("tile height, px"))
      .param(ParamSpec::Double("overlap").def(0.2).range(0.0, 0.9)
          .doc("fraction of a tile shared with its neighbour (at least; spread evenly)"))
      .param(ParamSpec::Bool("full_frame_pass").def(true)
          .doc("also look at the whole frame (downsampled) for persons larger than a tile"))
      .param(ParamSpec::Int("image_width").def(0).range(0.0, 1e6)
          .doc("image width, px, when no camera is connected (0: from camera)"))
      .param(ParamSpec::Int("image_height").def(0).range(0.0, 1e6)
          .doc("image height, px, when no camera is connected (0: from camera)"));
}

Status TiledRoiNode::open(const Params& p, const NodeContext&) {
  tiling_.tile_width = int(p.get<std::int64_t>("tile_width"));
  tiling_.tile_height = int(p.get<std::int64_t>("tile_height"));
  tiling_.overlap = p.get<double>("overlap");
  full_frame_ = p.get<bool>("full_frame_pass");
  fixed_w_ = int(p.get<std::int64_t>("image_width"));
  fixed_h_ = int(p.get<std::int64_t>("image_height"));
  if ((fixed_w_ > 0) != (fixed_h_ > 0)) return InvalidArgument("set both image_width and image_height, or neither");
  return OkStatus();
}

Status TiledRoiNode::process(ProcessContext& ctx) {
  int w = fixed_w_, h = fixed_h_;
  if (w <= 0) {
    const CameraInfo* cam = ctx.get(kCamera);
    if (!cam) return ctx.did_not_run("no camera info yet (connect `camera` or set image_width / image_height)");
    w = cam->intrinsics.width;
    h = cam->intrinsics.height;
    if (w <= 0 || h <= 0) return InvalidArgument("camera info has no image size (intrinsics.width / height)");
  }
  auto tiles = tile_image(w, h, tiling_);
  if (!tiles) return tiles.status();
  RegionsOfInterest set;
  set.image_width = w;
  set.image_height = h;
  set.regions = std::move(*tiles);
  const RegionOfInterest whole{0, 0, double(w), double(h), RegionOfInterest::Origin::kFullFrame};
  // A single tile that is the whole image needs no second pass.
  if (full_frame_ && !(set.regions.size() == 1 && set.regions[0].width == w && set.regions[0].height == h))
    set.regions.push_back(whole);
  ctx.emit(kRois, std::move(set));
  ctx.emit(kRoi, whole);
  return OkStatus();
}

}  // namespace mcdt::vision
