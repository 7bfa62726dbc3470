#include "mcdt/eval/detector_noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mcdt/vision/boxes.hpp"

namespace mcdt::eval {

namespace {

bool finite_box(const Box& b) {
  return std::isfinite(b.left) && std::isfinite(b.top) && std::isfinite(b.right) && std::isfinite(b.bottom);
}

EdgeNoise summarise(std::vector<double> e) {
  EdgeNoise n;
  n.count = e.size();
  if (e.empty()) return n;
  double s = 0;
  for (double v : e) s += v;
  n.mean = s / double(e.size());
  double ss = 0;
  for (double v : e) ss += (v - n.mean) * (v - n.mean);
  n.variance = e.size() > 1 ? ss / double(e.size() - 1) : 0.0;
  auto median = [](std::vector<double>& v) {
    const std::size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + long(m), v.end());
    double med = v[m];
    if (v.size() % 2 == 0) med = 0.5 * (med + *std::max_element(v.begin(), v.begin() + long(m)));
    return med;
  };
  const double med = median(e);
  for (double& v : e) v = std::abs(v - med);
  const double mad = 1.4826 * median(e);
  n.robust_variance = mad * mad;
  return n;
}

}  // namespace

Result<DetectorNoiseModel> characterize_detector(const std::vector<NoiseSample>& samples,
                                                 const CharacterizationOptions& o) {
  if (!(o.match_iou > 0 && o.match_iou <= 1)) {
    return InvalidArgument("characterize_detector: match_iou must be in (0, 1], got " + std::to_string(o.match_iou));
  }
  if (!(o.truncation_tolerance_px >= 0)) {
    return InvalidArgument("characterize_detector: truncation_tolerance_px must be >= 0");
  }
  bool increasing = o.relative_height_bins.size() >= 2;
  for (std::size_t i = 0; i + 1 < o.relative_height_bins.size(); ++i) {
    increasing = increasing && o.relative_height_bins[i] < o.relative_height_bins[i + 1];
  }
  if (!increasing) {
    return InvalidArgument("characterize_detector: relative_height_bins must be at least 2 increasing edges");
  }
  DetectorNoiseModel model;
  for (std::size_t i = 0; i + 1 < o.relative_height_bins.size(); ++i) {
    model.chance.push_back({o.relative_height_bins[i], o.relative_height_bins[i + 1], 0, 0});
  }
  std::vector<double> top, bottom, left, right;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const NoiseSample& s = samples[k];
    const std::string where = "characterize_detector: sample " + std::to_string(k) + ": ";
    const RegionOfInterest& r = s.roi;
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !(r.width > 0) || !(r.height > 0) ||
        !std::isfinite(r.width) || !std::isfinite(r.height)) {
      return InvalidArgument(where + "the ROI must be finite with a positive size");
    }
    if (!finite_box(s.truth) || !(s.truth.bottom > s.truth.top) || !(s.truth.right > s.truth.left)) {
      return InvalidArgument(where + "the true box must be finite with bottom > top and right > left");
    }
    ++model.frames;
    // The match: highest IoU with the truth, at least match_iou. NaN boxes never match.
    std::size_t best = s.detections.size();
    double best_iou = o.match_iou;
    for (std::size_t i = 0; i < s.detections.size(); ++i) {
      if (!finite_box(s.detections[i])) continue;
      const double v = vision::iou(s.detections[i], s.truth);
      if (v >= best_iou) {
        best_iou = v;
        best = i;
      }
    }
    model.false_positives += s.detections.size() - (best < s.detections.size() ? 1 : 0);
    const bool overlaps = s.truth.left < r.x + r.width && s.truth.right > r.x && s.truth.top < r.y + r.height &&
                          s.truth.bottom > r.y;
    if (!overlaps) continue;
    const double rel = s.truth.height() / r.height;
    for (ChanceBin& b : model.chance) {
      if (rel >= b.lo && rel < b.hi) {
        ++b.trials;
        if (best < s.detections.size()) ++b.hits;
      }
    }
    if (best == s.detections.size()) continue;
    ++model.matched;
    const Box& d = s.detections[best];
    const double tol = o.truncation_tolerance_px;
    if (s.truth.top > r.y + tol) top.push_back((d.top - s.truth.top) / r.height);
    if (s.truth.bottom < r.y + r.height - tol) bottom.push_back((d.bottom - s.truth.bottom) / r.height);
    if (s.truth.left > r.x + tol) left.push_back((d.left - s.truth.left) / r.width);
    if (s.truth.right < r.x + r.width - tol) right.push_back((d.right - s.truth.right) / r.width);
  }
  model.top = summarise(std::move(top));
  model.bottom = summarise(std::move(bottom));
  model.left = summarise(std::move(left));
  model.right = summarise(std::move(right));
  return model;
}

std::string to_markdown(const DetectorNoiseModel& m) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%zu frames, %zu matched, %.3f false positives per frame\n\n", m.frames,
                m.matched, m.false_positives_per_frame());
  out += line;
  out += "| edge | variance (of ROI side^2) | robust variance | mean (bias, of ROI side) | n |\n|---|---|---|---|---|\n";
  const std::pair<const char*, const EdgeNoise*> edges[] = {
      {"top", &m.top}, {"bottom", &m.bottom}, {"left", &m.left}, {"right", &m.right}};
  for (const auto& [name, e] : edges) {
    std::snprintf(line, sizeof line, "| %s | %.5f | %.5f | %+.4f | %zu |\n", name, e->variance, e->robust_variance,
                  e->mean, e->count);
    out += line;
  }
  out += "\n| relative height | trials | detection chance |\n|---|---|---|\n";
  for (const ChanceBin& b : m.chance) {
    if (b.trials == 0) continue;
    std::snprintf(line, sizeof line, "| %.2f - %.2f | %zu | %.3f |\n", b.lo, b.hi, b.trials, b.chance());
    out += line;
  }
  return out;
}

std::string to_box_to_world_yaml(const DetectorNoiseModel& m, bool robust) {
  auto v = [&](const EdgeNoise& e) { return robust ? e.robust_variance : e.variance; };
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "# box_to_world edge noise, measured (%zu matched boxes%s)\n"
                "params: {edge_rel_var_top: %.5f, edge_rel_var_bottom: %.5f, edge_rel_var_left: %.5f, "
                "edge_rel_var_right: %.5f}\n",
                m.matched, robust ? ", robust variances" : "", v(m.top), v(m.bottom), v(m.left), v(m.right));
  return buf;
}

}  // namespace mcdt::eval
