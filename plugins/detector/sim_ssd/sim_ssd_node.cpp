#include "sim_ssd_node.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/log.hpp>
#include <mcdt/messages/sim.hpp>

namespace mcdt::sim {

Box noisy_box(const Box& visible, const double noise[4], const double sd[4], const RegionOfInterest& roi,
              bool* crossed) {
  const double L = roi.x, T = roi.y, R = roi.x + roi.width, B = roi.y + roi.height;
  const double top = std::clamp(visible.top + noise[0] * sd[0], T, B);
  const double bottom = std::clamp(visible.bottom + noise[1] * sd[1], T, B);
  const double left = std::clamp(visible.left + noise[2] * sd[2], L, R);
  const double right = std::clamp(visible.right + noise[3] * sd[3], L, R);
  // Edges that cross are put back in order: the occurrence of a detection is the chance
  // model's alone (it already holds the misses), the noise only moves edges. Ordering keeps
  // each edge pair's midpoint, so the centre's noise is the model's.
  if (crossed) *crossed = right - left < 1.0 || bottom - top < 1.0;
  Box b{std::min(left, right), std::min(top, bottom), std::max(left, right), std::max(top, bottom)};
  // A box thinner than a pixel is widened to one pixel about its centre, inside the ROI.
  auto widen = [](double& lo, double& hi, double min_edge, double max_edge) {
    if (hi - lo >= 1.0) return;
    const double c = std::clamp(0.5 * (lo + hi), min_edge + 0.5, max_edge - 0.5);
    lo = c - 0.5, hi = c + 0.5;
  };
  widen(b.left, b.right, L, R);
  widen(b.top, b.bottom, T, B);
  return b;
}

NodeDescriptor SimSsdNode::describe() {
  return NodeDescriptor("sim_ssd", NodeKind::kDetector,
                        "Simulated SSD300 person detector: ground-truth box, ROI-relative edge noise, "
                        "size-dependent detection chance, truncation by the ROI, false positives.")
      .input(kView, "what the camera sees (true person box)")
      .optional_input(kRoi, "where to look; the whole image when absent")
      .output(kDetections, "boxes in full-image pixels, with the ROI used")
      .param(ParamSpec::Double("rel_var_top").def(0.0014).range(0.0, 1.0)
          .doc("top-edge variance / ROI height^2 (paper Table I)"))
      .param(ParamSpec::Double("rel_var_bottom").def(0.0045).range(0.0, 1.0)
          .doc("bottom-edge variance / ROI height^2"))
      .param(ParamSpec::Double("rel_var_left").def(0.0039).range(0.0, 1.0).doc("left-edge variance / ROI width^2"))
      .param(ParamSpec::Double("rel_var_right").def(0.0035).range(0.0, 1.0).doc("right-edge variance / ROI width^2"))
      .param(ParamSpec::Double("zero_chance_below").def(0.10).range(0.0, 1.0)
          .doc("relative height with no detection (paper: 10 %)"))
      .param(ParamSpec::Double("full_chance_above").def(0.30).range(0.0, 1.0)
          .doc("relative height from which the chance is maximal (paper: 30 %)"))
      .param(ParamSpec::Double("max_detection_chance").def(0.95).range(0.0, 1.0)
          .doc("chance above full_chance_above (assumption: the paper gives no figure)"))
      .param(ParamSpec::Double("min_visible_fraction").def(0.3).range(0.0, 1.0)
          .doc("a person cut by the ROI to less than this fraction of its height is not detected"))
      .param(ParamSpec::Double("false_positive_rate").def(0.02).range(0.0, 10.0)
          .doc("mean false boxes per frame (assumption)"));
}

Status SimSsdNode::open(const Params& p, const NodeContext& context) {
  name_ = context.node_name;
  rel_var_[0] = p.get<double>("rel_var_top");
  rel_var_[1] = p.get<double>("rel_var_bottom");
  rel_var_[2] = p.get<double>("rel_var_left");
  rel_var_[3] = p.get<double>("rel_var_right");
  zero_at_ = p.get<double>("zero_chance_below");
  full_at_ = p.get<double>("full_chance_above");
  if (!(full_at_ > zero_at_))
    return InvalidArgument("full_chance_above (" + std::to_string(full_at_) + ") must exceed zero_chance_below (" +
                           std::to_string(zero_at_) + ")");
  max_chance_ = p.get<double>("max_detection_chance");
  min_visible_fraction_ = p.get<double>("min_visible_fraction");
  fp_rate_ = p.get<double>("false_positive_rate");
  return OkStatus();
}

double SimSsdNode::detection_chance(double h) const {
  if (h <= zero_at_) return 0.0;
  if (h >= full_at_) return max_chance_;
  return max_chance_ * (h - zero_at_) / (full_at_ - zero_at_);
}

Status SimSsdNode::process(ProcessContext& ctx) {
  const SimulatedView* view = ctx.get(kView);
  if (!view) return ctx.did_not_run("no view");
  Detections out;
  out.image_width = view->image_width;
  out.image_height = view->image_height;
  RegionOfInterest roi{0, 0, double(view->image_width), double(view->image_height), RegionOfInterest::Origin::kFullFrame};
  if (const auto* r = ctx.get(kRoi); r && !r->empty()) roi = *r;
  const double L = std::max(0.0, roi.x), T = std::max(0.0, roi.y);
  const double R = std::min<double>(view->image_width, roi.x + roi.width);
  const double B = std::min<double>(view->image_height, roi.y + roi.height);
  if (!(R > L && B > T)) return InvalidArgument("ROI does not overlap the image");
  out.roi = RegionOfInterest{L, T, R - L, B - T, roi.origin};
  const double roi_w = R - L, roi_h = B - T;

  auto& rng = ctx.rng();
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  // Draw every random number of a frame whether or not it is used, so that changing one
  // decision (an ROI, a chance) does not shift the noise of later frames.
  const double u_detect = uni(rng);
  double noise[4];
  for (double& n : noise) n = gauss(rng);
  const double u_score = uni(rng);
  ++stats_.runs;

  if (view->person_in_front && !view->person_occluded) {
    const auto& gt = view->person_box;
    const double vt = std::max(gt.top, T), vb = std::min(gt.bottom, B);
    const double vl = std::max(gt.left, L), vr = std::min(gt.right, R);
    if (vb > vt && vr > vl && (vb - vt) >= min_visible_fraction_ * gt.height()) {
      ++stats_.visible_in_roi;
      if (u_detect < detection_chance((vb - vt) / roi_h)) {
        const double sd[4] = {std::sqrt(rel_var_[0]) * roi_h, std::sqrt(rel_var_[1]) * roi_h,
                              std::sqrt(rel_var_[2]) * roi_w, std::sqrt(rel_var_[3]) * roi_w};
        bool crossed = false;
        Box b = noisy_box(Box{vl, vt, vr, vb}, noise, sd, out.roi, &crossed);
        stats_.edges_crossed += crossed;
        b.score = static_cast<float>(0.5 + 0.5 * u_score);
        b.class_id = 15;  // VOC person
        out.boxes.push_back(b);
        ++stats_.detected;
      }
    }
  }
  std::poisson_distribution<int> n_false(fp_rate_);
  const int fps = n_false(rng);
  for (int i = 0; i < fps; ++i) {
    const double h = roi_h * (0.1 + 0.5 * uni(rng));
    const double w = std::min(roi_w, 0.4 * h);
    const double x = L + (roi_w - w) * uni(rng), y = T + (roi_h - h) * uni(rng);
    Box b;
    b.left = x, b.right = x + w, b.top = y, b.bottom = y + h;
    b.score = static_cast<float>(0.3 + 0.3 * uni(rng));
    b.class_id = 15;
    out.boxes.push_back(b);
  }
  ctx.emit(kDetections, std::move(out));
  return OkStatus();
}

void SimSsdNode::close() {
  // The NND decomposition: runs, how many had the person visible in the ROI, how many of
  // those the chance model detected, and how many of those had crossed edges (a miss under
  // the earlier model that dropped them). mcdt run -v shows it.
  const auto pct = [](std::uint64_t a, std::uint64_t b) { return b ? 100.0 * double(a) / double(b) : 0.0; };
  mcdt::logf(mcdt::LogLevel::kInfo,
             "%s: sim_ssd: %llu runs, person visible in the ROI %.1f %%, detected %.1f %% of those (%.1f %% of runs); "
             "edges crossed (reordered, kept) in %.1f %% of detections\n",
             name_.c_str(), (unsigned long long)stats_.runs, pct(stats_.visible_in_roi, stats_.runs),
             pct(stats_.detected, stats_.visible_in_roi), pct(stats_.detected, stats_.runs),
             pct(stats_.edges_crossed, stats_.detected));
}

}  // namespace mcdt::sim
