#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mcdt/detector.hpp"
#include "mcdt/messages/frame.hpp"
#include "mcdt/vision/boxes.hpp"
#include "mcdt/vision/encoding.hpp"

namespace mcdt {

namespace {

std::string describe_roi(const RegionOfInterest& r) {
  return "ROI [" + std::to_string(int(r.x)) + ", " + std::to_string(int(r.y)) + ", " + std::to_string(int(r.width)) +
         " x " + std::to_string(int(r.height)) + "]";
}

}  // namespace

Result<DetectorRunResult> run_detector(Detector& detector, const cv::Mat& image, const std::string& encoding,
                                       const std::vector<RegionOfInterest>& regions,
                                       const DetectorRunOptions& options) {
  if (image.empty()) return InvalidArgument("empty image");
  if (int(regions.size()) > options.max_regions)
    return InvalidArgument(std::to_string(regions.size()) + " regions in one frame, more than max_regions = " +
                           std::to_string(options.max_regions));
  DetectorRunResult res;
  res.detections.image_width = image.cols;
  res.detections.image_height = image.rows;
  std::vector<RegionOfInterest> todo = regions;
  if (todo.empty()) todo.push_back(vision::whole_image_roi(image.size()));

  vision::ResizeSpec spec = detector.input_spec();
  spec.interpolation = options.interpolation;
  std::vector<Box> all;
  double L = 1e300, T = 1e300, R = -1e300, B = -1e300;
  bool any = false;
  for (const RegionOfInterest& roi : todo) {
    if (vision::pixel_rect(roi, image.size()).area() <= 0) continue;
    auto crop = vision::crop_and_resize(image, roi, spec);
    if (!crop) return crop.status();
    cv::Mat input;
    MCDT_RETURN_IF_ERROR(vision::to_bgr8(crop->input, encoding, input));
    auto boxes = detector.detect(input);
    ++res.detector_calls;
    if (!boxes) return boxes.status().with_context(describe_roi(roi));
    for (const Box& b : *boxes) {
      Box m = crop->to_image(b);
      if (m.width() > 0 && m.height() > 0) all.push_back(m);
    }
    const cv::Rect& s = crop->source;
    L = std::min(L, double(s.x));
    T = std::min(T, double(s.y));
    R = std::max(R, double(s.x + s.width));
    B = std::max(B, double(s.y + s.height));
    if (!any) res.detections.roi.origin = roi.origin;
    any = true;
  }
  if (!any) return InvalidArgument("no region overlaps the " + std::to_string(image.cols) + "x" +
                                   std::to_string(image.rows) + " image");
  res.detections.roi.x = L;
  res.detections.roi.y = T;
  res.detections.roi.width = R - L;
  res.detections.roi.height = B - T;
  res.detections.boxes = res.detector_calls > 1 ? vision::nms(std::move(all), options.merge_iou, true) : std::move(all);
  return res;
}

namespace detail {

NodeDescriptor detector_node_descriptor(const std::string& type_name, const std::string& doc) {
  return NodeDescriptor(type_name, NodeKind::kDetector, doc)
      .input(DetectorPorts::kImage, "the frame to look at (trigger)")
      .optional_input(DetectorPorts::kRoi, "where to look (latest, usually feedback); absent/empty: whole image")
      .optional_input(DetectorPorts::kRois, "several regions for this frame (tiles); precedence over `roi`")
      .output(DetectorPorts::kDetections, "boxes in full-image pixels, with the region looked at")
      .param(ParamSpec::String("interpolation").def("linear").one_of({"linear", "area", "pyr_linear", "nearest"})
          .doc("ROI resize: linear (cost ~ detector input), area / pyr_linear (anti-aliased, cost ~ ROI "
               "pixels), nearest"))
      .param(ParamSpec::Double("merge_iou").def(0.5).range(0.0, 1.0)
          .doc("NMS IoU threshold merging boxes of several regions of one frame"))
      .param(ParamSpec::Int("max_regions").def(4096).range(1.0, 1e6)
          .doc("most regions accepted in one frame (more is an error)"));
}

Result<DetectorRunOptions> detector_run_options(const Params& p) {
  DetectorRunOptions o;
  auto interp = vision::parse_interpolation(p.get_or<std::string>("interpolation", "linear"));
  if (!interp) return interp.status();
  o.interpolation = *interp;
  o.merge_iou = p.get_or<double>("merge_iou", 0.5);
  o.max_regions = int(p.get_or<std::int64_t>("max_regions", 4096));
  return o;
}

Status process_detector(Detector& detector, const DetectorRunOptions& options, ProcessContext& ctx,
                        std::uint64_t& calls) {
  const Frame* frame = ctx.get(DetectorPorts::kImage);
  if (!frame) return ctx.did_not_run("no image");
  if (frame->image.empty()) return ctx.did_not_run("empty image");
  std::vector<RegionOfInterest> regions;
  if (const auto* set = ctx.get(DetectorPorts::kRois); set && !set->regions.empty()) {
    regions = set->regions;
  } else if (const auto* roi = ctx.get(DetectorPorts::kRoi); roi && !roi->empty()) {
    regions.push_back(*roi);
  }
  bool overlaps = regions.empty();
  for (const auto& r : regions) overlaps = overlaps || vision::pixel_rect(r, frame->image.size()).area() > 0;
  if (!overlaps) return ctx.did_not_run("no ROI overlaps the image");
  auto res = run_detector(detector, frame->image, frame->encoding, regions, options);
  if (!res) return res.status();
  calls += res->detector_calls;
  ctx.emit(DetectorPorts::kDetections, std::move(res->detections));
  return OkStatus();
}

}  // namespace detail

}  // namespace mcdt
