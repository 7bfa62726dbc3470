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

/// One edge error: relative to the ROI side R, with the true box side B.
struct EdgeError {
  double rel, roi_side, box_side;
};

/// Least squares e^2 ~ a R^2 + b B^2 with a, b >= 0 (e about the mean, in px).
void fit_two_terms(const std::vector<EdgeError>& errors, double mean, EdgeNoise* n) {
  double s11 = 0, s12 = 0, s22 = 0, t1 = 0, t2 = 0;
  for (const EdgeError& x : errors) {
    const double e = (x.rel - mean) * x.roi_side, y = e * e;
    const double r = x.roi_side * x.roi_side, b = x.box_side * x.box_side;
    s11 += r * r, s12 += r * b, s22 += b * b, t1 += r * y, t2 += b * y;
  }
  const double det = s11 * s22 - s12 * s12;
  double a = det > 0 ? (t1 * s22 - t2 * s12) / det : 0, b = det > 0 ? (s11 * t2 - s12 * t1) / det : 0;
  if (!(det > 0) || a < 0 || b < 0) {
    // On the boundary: the better of the one-term fits.
    const double a_only = s11 > 0 ? std::max(0.0, t1 / s11) : 0, b_only = s22 > 0 ? std::max(0.0, t2 / s22) : 0;
    double ra = 0, rb = 0;
    for (const EdgeError& x : errors) {
      const double e = (x.rel - mean) * x.roi_side, y = e * e;
      ra += std::pow(y - a_only * x.roi_side * x.roi_side, 2);
      rb += std::pow(y - b_only * x.box_side * x.box_side, 2);
    }
    a = ra <= rb ? a_only : 0;
    b = ra <= rb ? 0 : b_only;
  }
  n->roi_part = a;
  n->box_part = b;
}

EdgeNoise summarise(const std::vector<EdgeError>& errors) {
  std::vector<double> e;
  e.reserve(errors.size());
  for (const EdgeError& x : errors) e.push_back(x.rel);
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
  fit_two_terms(errors, n.mean, &n);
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
  std::vector<EdgeError> top, bottom, left, right;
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
    const double th = s.truth.height(), tw = s.truth.width();
    if (s.truth.top > r.y + tol) top.push_back({(d.top - s.truth.top) / r.height, r.height, th});
    if (s.truth.bottom < r.y + r.height - tol) bottom.push_back({(d.bottom - s.truth.bottom) / r.height, r.height, th});
    if (s.truth.left > r.x + tol) left.push_back({(d.left - s.truth.left) / r.width, r.width, tw});
    if (s.truth.right < r.x + r.width - tol) right.push_back({(d.right - s.truth.right) / r.width, r.width, tw});
  }
  model.top = summarise(top);
  model.bottom = summarise(bottom);
  model.left = summarise(left);
  model.right = summarise(right);
  return model;
}

std::string to_markdown(const DetectorNoiseModel& m) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%zu frames, %zu matched, %.3f false positives per frame\n\n", m.frames,
                m.matched, m.false_positives_per_frame());
  out += line;
  out += "| edge | variance (of ROI side^2) | robust variance | mean (bias, of ROI side) | two-term fit: ROI part + box part "
         "(of box side^2) | n |\n|---|---|---|---|---|---|\n";
  const std::pair<const char*, const EdgeNoise*> edges[] = {
      {"top", &m.top}, {"bottom", &m.bottom}, {"left", &m.left}, {"right", &m.right}};
  for (const auto& [name, e] : edges) {
    std::snprintf(line, sizeof line, "| %s | %.5f | %.5f | %+.4f | %.5f + %.5f | %zu |\n", name, e->variance,
                  e->robust_variance, e->mean, e->roi_part, e->box_part, e->count);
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

std::string to_box_to_world_yaml(const DetectorNoiseModel& m, NoiseFit fit) {
  char buf[640];
  if (fit == NoiseFit::kRoiPlusBox) {
    std::snprintf(buf, sizeof buf,
                  "# box_to_world edge noise, measured (%zu matched boxes, two-term fit)\n"
                  "params: {edge_rel_var_top: %.5f, edge_rel_var_bottom: %.5f, edge_rel_var_left: %.5f, "
                  "edge_rel_var_right: %.5f,\n         edge_box_rel_var_top: %.5f, edge_box_rel_var_bottom: %.5f, "
                  "edge_box_rel_var_left: %.5f, edge_box_rel_var_right: %.5f}\n",
                  m.matched, m.top.roi_part, m.bottom.roi_part, m.left.roi_part, m.right.roi_part, m.top.box_part,
                  m.bottom.box_part, m.left.box_part, m.right.box_part);
    return buf;
  }
  const bool robust = fit == NoiseFit::kRobust;
  auto v = [&](const EdgeNoise& e) { return robust ? e.robust_variance : e.variance; };
  std::snprintf(buf, sizeof buf,
                "# box_to_world edge noise, measured (%zu matched boxes%s)\n"
                "params: {edge_rel_var_top: %.5f, edge_rel_var_bottom: %.5f, edge_rel_var_left: %.5f, "
                "edge_rel_var_right: %.5f}\n",
                m.matched, robust ? ", robust variances" : "", v(m.top), v(m.bottom), v(m.left), v(m.right));
  return buf;
}

}  // namespace mcdt::eval
