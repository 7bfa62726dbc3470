#pragma once

#include <cstdint>
#include <string>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/node.hpp>

namespace mcdt::sim {

/// The detected box: the visible true box with the edge noise `noise[i] * sd[i]` (top,
/// bottom, left, right), cut to the ROI, crossed edges put back in order and widened to at
/// least one pixel. A detection that the chance model drew is never lost to its noise.
/// `crossed`, when given, says whether the noisy edges crossed (or came within a pixel).
Box noisy_box(const Box& visible, const double noise[4], const double sd[4], const RegionOfInterest& roi,
              bool* crossed = nullptr);

/// A simulated SSD300 person detector driven by the ground truth and the ROI it is given.
///
/// It looks only at the ROI (the whole image when none arrived yet). The person's true box,
/// cut to the ROI, is detected with a chance that depends on its height relative to the
/// ROI: 0 up to 10 %, rising linearly to `max_detection_chance` at 30 % (paper Sec. III-D).
/// Each edge gets Gaussian noise with the paper's variances relative to the ROI side (top
/// and bottom: ROI height; left and right: ROI width), and the box is cut to the ROI, so a
/// person the ROI truncates gives a truncated box. False positives: Poisson per frame.
/// Set `service_time_ms: 257` on the node (3.89 Hz) so frames arriving while it is busy
/// are skipped and counted.
///
///   - name: detector
///     plugin: sim_ssd
///     service_time_ms: 257
///     inputs:
///       view: world/sim.view                # accept: own
///       roi: {from: roi.roi, feedback: true, max_staleness_ms: 2000}
class SimSsdNode : public Node {
 public:
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  /// Detection chance for a person whose visible height is `relative_height` of the ROI.
  double detection_chance(double relative_height) const;

 private:
  double rel_var_[4] = {0.0014, 0.0045, 0.0039, 0.0035};  // top, bottom, left, right
  double zero_at_ = 0.10, full_at_ = 0.30, max_chance_ = 0.95;
  double fp_rate_ = 0.02;
  double min_visible_fraction_ = 0.3;
  std::string name_;
  struct {
    std::uint64_t runs = 0, visible_in_roi = 0, detected = 0, edges_crossed = 0;
  } stats_;
};

}  // namespace mcdt::sim
