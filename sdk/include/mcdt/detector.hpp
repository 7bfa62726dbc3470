#pragma once
/// \file
/// The small interface for the common case: a detector author writes detect(image) ->
/// boxes on an already cropped and resized ROI; DetectorNode<D> wraps it into a node.
///
/// \code
///   class MyDetector : public mcdt::Detector {
///    public:
///     static constexpr const char* kTypeName = "my_detector";
///     static constexpr const char* kDoc = "Finds persons with ...";
///     static std::vector<mcdt::ParamSpec> params() { return {...}; }   // its own params
///     mcdt::Status open(const mcdt::Params& p, const mcdt::NodeContext&) override;
///     mcdt::vision::ResizeSpec input_spec() const override { return {300, 300}; }
///     mcdt::Result<std::vector<mcdt::Box>> detect(const cv::Mat& input) override;
///   };
///   MCDT_PLUGIN("my_detector", "...") { plugin.add<mcdt::DetectorNode<MyDetector>>(); }
/// \endcode
///
/// The node DetectorNode<D> has
///
///   inputs   image   mcdt.Frame/1           trigger: the frame to look at
///            roi     mcdt.Roi/1             optional (latest, feedback): where to look;
///                                           absent or empty = the whole image
///            rois    mcdt.RoiSet/1          optional (latest): several regions this frame
///                                           (tiles); takes precedence over `roi`
///   output   detections  mcdt.Detections/1  boxes in full-image pixels, the frame's stamp
///
/// and, besides the detector's own parameters, `interpolation` (linear | area |
/// pyr_linear | nearest, see vision/roi_crop.hpp), `merge_iou` (NMS across the regions
/// of one frame) and `max_regions`.
///
/// For each region: crop (a view) -> resize to input_spec() -> colour to BGR8 -> detect
/// -> map to full-image pixels, cut to the region. Several regions: all boxes merged by
/// per-class NMS. A ROI that does not overlap the image is a did_not_run (not "ran and
/// found nothing"). Detections::roi is the region looked at (bounding box of all regions
/// for a set).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "mcdt/descriptor.hpp"
#include "mcdt/messages/detections.hpp"
#include "mcdt/messages/frame.hpp"
#include "mcdt/messages/roi.hpp"
#include "mcdt/messages/roi_set.hpp"
#include "mcdt/node.hpp"
#include "mcdt/params.hpp"
#include "mcdt/status.hpp"
#include "mcdt/vision/roi_crop.hpp"

namespace mcdt {

/// A black-box detector on a prepared input (BGR8, the ROI resized per input_spec()).
class Detector {
 public:
  virtual ~Detector() = default;
  /// Parameters as declared by the detector's params() plus the node's common ones.
  virtual Status open(const Params& params, const NodeContext& context) {
    (void)params;
    (void)context;
    return OkStatus();
  }
  /// How a ROI is fitted to the input; called after open(), once per region. The node
  /// overrides `interpolation` with its own parameter.
  virtual vision::ResizeSpec input_spec() const = 0;
  /// Boxes in `input` pixels (edge convention). `input` is read-only (may be a view).
  virtual Result<std::vector<Box>> detect(const cv::Mat& input) = 0;
  virtual void close() {}
};

/// The node-independent part of a detector node; usable without the engine (tests,
/// benchmarks, apps).
struct DetectorRunOptions {
  vision::Interpolation interpolation = vision::Interpolation::kLinear;
  double merge_iou = 0.5;   ///< NMS IoU across the regions of one frame
  int max_regions = 4096;   ///< more regions in one frame is an error
};

/// What one frame gave.
struct DetectorRunResult {
  Detections detections;
  int detector_calls = 0;  ///< detect() calls made (regions that overlapped the image)
};

/// Runs `detector` on `regions` of `image` (empty list: the whole image). `image` may be
/// BGR8, RGB8 (encoding "rgb8") or mono8; the detector always gets BGR8. NotFound-like
/// InvalidArgument when no region overlaps the image (the caller decides whether that is
/// a did_not_run). Errors of detect() are returned with the region prefixed.
Result<DetectorRunResult> run_detector(Detector& detector, const cv::Mat& image, const std::string& encoding,
                                       const std::vector<RegionOfInterest>& regions,
                                       const DetectorRunOptions& options = {});

/// The ports of every DetectorNode<D> (port.hpp), for process() and for tests.
struct DetectorPorts {
  static constexpr Input<Frame> kImage{"image"};
  static constexpr Input<RegionOfInterest> kRoi{"roi"};
  static constexpr Input<RegionsOfInterest> kRois{"rois"};
  static constexpr Output<Detections> kDetections{"detections"};
};

namespace detail {
/// Ports and common parameters of every DetectorNode.
NodeDescriptor detector_node_descriptor(const std::string& type_name, const std::string& doc);
Result<DetectorRunOptions> detector_run_options(const Params& params);
/// One process() of a detector node.
Status process_detector(Detector& detector, const DetectorRunOptions& options, ProcessContext& ctx,
                        std::uint64_t& calls);
}  // namespace detail

/// Wraps a Detector D (default-constructible, with static kTypeName, kDoc and params())
/// into a node.
template <class D>
class DetectorNode final : public Node {
 public:
  using Ports = DetectorPorts;
  static NodeDescriptor describe() {
    NodeDescriptor d = detail::detector_node_descriptor(D::kTypeName, D::kDoc);
    for (ParamSpec& p : D::params()) d.param(std::move(p));
    return d;
  }
  Status open(const Params& params, const NodeContext& context) override {
    auto opts = detail::detector_run_options(params);
    if (!opts) return opts.status();
    options_ = *opts;
    return detector_.open(params, context);
  }
  Status process(ProcessContext& ctx) override {
    return detail::process_detector(detector_, options_, ctx, calls_);
  }
  void close() override { detector_.close(); }

  D& detector() { return detector_; }
  /// detect() calls so far (a frame with N tiles counts N).
  std::uint64_t detector_calls() const { return calls_; }

 private:
  D detector_;
  DetectorRunOptions options_;
  std::uint64_t calls_ = 0;
};

}  // namespace mcdt
