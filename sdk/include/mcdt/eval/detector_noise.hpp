#pragma once
/// \file
/// Detector noise characterisation (paper Sec. III-D, Table I): from frames with a known
/// true person box and the ROI the detector was given, estimate what box_to_world and
/// sim_ssd need to model a detector:
///
///   - per-edge error relative to the ROI side (top/bottom: ROI height; left/right: ROI
///     width): mean (the detector's bias) and variance about it, plus a robust variance
///     ((1.4826 MAD)^2, for detectors with occasional wild boxes);
///   - the detection chance per bin of relative height (true box height / ROI height);
///   - false positives per frame (detections that are not the match).
///
/// A detection matches when its IoU with the true box is the highest and at least
/// `match_iou`. An edge whose TRUE position lies outside the ROI, or within
/// `truncation_tolerance_px` of its border, is truncated: its error is not counted (the
/// measurement model gives such an edge (ROI side)^2 / 4). Frames whose true box does not
/// overlap the ROI count only for false positives.
///
/// Matching selects: where the edge noise is a sizeable fraction of the box (a person's
/// narrow box under Table I's 0.06 ROI-width sd on left and right), noisy boxes fall
/// below match_iou, are counted as a miss plus a false positive, and the variances come
/// out low (sim_ssd at relative height 0.5 and aspect 0.4: left/right ~30 % low).
/// Characterise on large boxes, or lower match_iou and watch the false-positive count.
///
/// \code
///   std::vector<mcdt::eval::NoiseSample> samples = ...;   // truth, roi, detections
///   auto model = mcdt::eval::characterize_detector(samples);
///   if (!model) return model.status();
///   std::cout << mcdt::eval::to_markdown(*model) << mcdt::eval::to_box_to_world_yaml(*model);
/// \endcode

#include <cstddef>
#include <string>
#include <vector>

#include "mcdt/messages/detections.hpp"
#include "mcdt/messages/roi.hpp"
#include "mcdt/status.hpp"

namespace mcdt::eval {

/// One frame: the true person box and the ROI (both full-image pixels) and what the
/// detector returned there.
struct NoiseSample {
  Box truth;
  RegionOfInterest roi;
  std::vector<Box> detections;
};

struct CharacterizationOptions {
  double match_iou = 0.3;
  double truncation_tolerance_px = 1.0;
  /// Edges of the relative-height bins for the detection chance.
  std::vector<double> relative_height_bins{0.0, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 1.0};
};

/// One edge's error relative to the ROI side.
struct EdgeNoise {
  std::size_t count = 0;
  double mean = 0;            ///< bias, fraction of the ROI side
  double variance = 0;        ///< about the mean, (fraction of the ROI side)^2
  double robust_variance = 0; ///< (1.4826 MAD)^2
  /// Two-term fit of the squared pixel error (about the mean):
  ///   e^2 ~ roi_part (ROI side)^2 + box_part (true box side)^2,
  /// least squares with both parts >= 0: box_to_world's edge_rel_var_* and
  /// edge_box_rel_var_* for a detector whose error scales with the person. The split is
  /// identified only when the box / ROI ratio varies widely across the samples (relative
  /// heights 0.2-0.9 separate them to ~10 %; 0.4-0.6 does not).
  double roi_part = 0, box_part = 0;
};

struct ChanceBin {
  double lo = 0, hi = 0;  ///< relative height range [lo, hi)
  std::size_t trials = 0, hits = 0;
  double chance() const { return trials ? double(hits) / double(trials) : 0.0; }
};

struct DetectorNoiseModel {
  EdgeNoise top, bottom, left, right;
  std::vector<ChanceBin> chance;
  std::size_t frames = 0, matched = 0, false_positives = 0;
  double false_positives_per_frame() const { return frames ? double(false_positives) / double(frames) : 0.0; }
};

/// InvalidArgument naming the sample on a NaN/inf or empty ROI, an inverted true box, or
/// bad options (match_iou outside (0, 1], bins not increasing).
Result<DetectorNoiseModel> characterize_detector(const std::vector<NoiseSample>& samples,
                                                 const CharacterizationOptions& options = {});

/// Table I layout (variances, means, counts) and the chance per relative height.
std::string to_markdown(const DetectorNoiseModel& model);
enum class NoiseFit {
  kRoiRelative,  ///< the paper's model: edge_rel_var_* = variance
  kRobust,       ///< the same with the robust variances
  kRoiPlusBox,   ///< the two-term fit: edge_rel_var_* and edge_box_rel_var_*
};
/// The box_to_world noise parameters as a YAML params block.
std::string to_box_to_world_yaml(const DetectorNoiseModel& model, NoiseFit fit = NoiseFit::kRoiRelative);

}  // namespace mcdt::eval
