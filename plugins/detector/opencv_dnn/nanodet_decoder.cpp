#include "nanodet_decoder.hpp"

#include <algorithm>
#include <cmath>

namespace mcdt::vision {

namespace {

int ceil_div(int a, int b) { return (a + b - 1) / b; }

std::string shapes_string(const std::vector<cv::Mat>& outs) {
  std::string s;
  for (const cv::Mat& m : outs) s += (s.empty() ? "" : ", ") + shape_string(m);
  return s;
}

/// Mean of softmax(logits[0..bins)) over the bin indices 0..bins-1 (max-shifted: no overflow).
double distribution_mean(const float* logits, int bins) {
  const float peak = *std::max_element(logits, logits + bins);
  double total = 0, weighted = 0;
  for (int j = 0; j < bins; ++j) {
    const double e = std::exp(double(logits[j]) - peak);
    total += e;
    weighted += e * j;
  }
  return weighted / total;
}

bool keep_class(const DecodeOptions& o, int c) {
  return o.class_ids.empty() || std::find(o.class_ids.begin(), o.class_ids.end(), c) != o.class_ids.end();
}

}  // namespace

Result<std::vector<NanoDetLevel>> match_nanodet_outputs(const std::vector<cv::Mat>& outs, const DecodeOptions& o) {
  const int dist_channels = 4 * (o.nanodet_reg_max + 1);
  const auto fail = [&](const std::string& why) {
    return InvalidArgument("outputs " + shapes_string(outs) + " do not fit decoder 'nanodet' (reg_max " +
                           std::to_string(o.nanodet_reg_max) + ", input " + std::to_string(o.input_width) + "x" +
                           std::to_string(o.input_height) + "): " + why +
                           "; expected per stride [1, N, C] scores and [1, N, " + std::to_string(dist_channels) +
                           "] box distributions, N = ceil(W/s) ceil(H/s)");
  };
  std::vector<NanoDetLevel> levels;
  for (const cv::Mat& m : outs) {
    if (m.dims != 3 || m.size[0] != 1 || m.depth() != CV_32F || m.size[1] < 1 || m.size[2] < 1)
      return fail(shape_string(m) + " is not a float [1, N, K] blob");
    const int n = m.size[1];
    int stride = 0;
    for (int s = 4; s <= 128 && !stride; s *= 2)
      if (ceil_div(o.input_width, s) * ceil_div(o.input_height, s) == n) stride = s;
    if (!stride) return fail(shape_string(m) + ": N = " + std::to_string(n) + " matches no stride 4..128");
    auto it = std::find_if(levels.begin(), levels.end(), [&](const NanoDetLevel& l) { return l.stride == stride; });
    if (it == levels.end()) {
      levels.push_back(NanoDetLevel{stride, ceil_div(o.input_width, stride), ceil_div(o.input_height, stride), {}, {}});
      it = levels.end() - 1;
    }
    cv::Mat& slot = m.size[2] == dist_channels ? it->distributions : it->scores;
    if (!slot.empty()) return fail("two outputs of the same kind at stride " + std::to_string(stride));
    slot = m;
  }
  if (levels.empty()) return fail("no outputs");
  for (const NanoDetLevel& l : levels)
    if (l.scores.empty() || l.distributions.empty())
      return fail("stride " + std::to_string(l.stride) + " lacks its " +
                  (l.scores.empty() ? "class scores" : "box distributions"));
  std::sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) { return a.stride < b.stride; });
  return levels;
}

Result<std::vector<Box>> decode_nanodet(const std::vector<cv::Mat>& outs, const DecodeOptions& o) {
  auto levels = match_nanodet_outputs(outs, o);
  if (!levels) return levels.status();
  const int bins = o.nanodet_reg_max + 1;
  const double W = o.input_width, H = o.input_height;
  std::vector<Box> boxes;
  for (const NanoDetLevel& l : *levels) {
    const int n = l.scores.size[1], classes = l.scores.size[2];
    const float* scores = l.scores.ptr<float>();
    const float* dist = l.distributions.ptr<float>();
    for (int i = 0; i < n; ++i) {
      const float* cell_scores = scores + std::size_t(i) * classes;
      const double cx = (i % l.grid_width + o.nanodet_center_offset) * l.stride;
      const double cy = (i / l.grid_width + o.nanodet_center_offset) * l.stride;
      bool have_sides = false;
      double d[4] = {0, 0, 0, 0};
      for (int c = 0; c < classes; ++c) {
        const float score = cell_scores[c];
        if (!(score >= o.score_threshold) || !keep_class(o, c)) continue;
        if (!have_sides) {
          for (int k = 0; k < 4; ++k) d[k] = l.stride * distribution_mean(dist + (std::size_t(i) * 4 + k) * bins, bins);
          have_sides = true;
        }
        Box b;
        b.left = std::clamp(cx - d[0], 0.0, W);
        b.top = std::clamp(cy - d[1], 0.0, H);
        b.right = std::clamp(cx + d[2], 0.0, W);
        b.bottom = std::clamp(cy + d[3], 0.0, H);
        b.score = score;
        b.class_id = c;
        if (b.width() > 0 && b.height() > 0) boxes.push_back(b);
      }
    }
  }
  return boxes;
}

}  // namespace mcdt::vision
