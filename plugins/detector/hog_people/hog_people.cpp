#include "hog_people.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

namespace mcdt::vision {

std::vector<ParamSpec> HogPeople::params() {
  return {
      ParamSpec::Int("input_height").def(256).range(128.0, 4096.0)
          .doc("ROI height after resizing, px (a person needs >= ~96 px of it; the window is 128 px)"),
      ParamSpec::Int("max_input_width").def(2048).range(64.0, 16384.0)
          .doc("cap on the resized ROI's width, px (very wide ROIs are shrunk further)"),
      ParamSpec::Double("border").def(0.125).range(0.0, 1.0)
          .doc("replicated border added on every side, fraction of input_height (16/128: the window margin)"),
      ParamSpec::Double("hit_threshold").def(0.0).range(-10.0, 10.0)
          .doc("SVM margin a window needs (cv::HOGDescriptor::detectMultiScale hitThreshold)"),
      ParamSpec::Double("score_threshold").def(0.0).range(-10.0, 100.0)
          .doc("drop grouped boxes whose SVM weight is below this"),
      ParamSpec::Int("win_stride").def(8).range(4.0, 64.0)
          .doc("window stride, px in the input (multiple of the 8 px cell is best)"),
      ParamSpec::Double("scale").def(1.05).range(1.01, 2.0).doc("pyramid scale step"),
      ParamSpec::Int("group_threshold").def(2).range(0.0, 100.0)
          .doc("detectMultiScale finalThreshold: overlapping windows needed to keep a box"),
      ParamSpec::Bool("tighten").def(true)
          .doc("shrink the 64x128 window to the person (1/8 off top and bottom, 1/4 off the sides) so "
               "the box edges are head and feet"),
      ParamSpec::Int("class_id").def(15).range(0.0, 1e6)
          .doc("class id written on the boxes (15: VOC person, as the SSD detectors)"),
  };
}

Status HogPeople::open(const Params& p, const NodeContext&) {
  input_height_ = int(p.get<std::int64_t>("input_height"));
  max_width_ = int(p.get<std::int64_t>("max_input_width"));
  border_ = p.get<double>("border");
  hit_threshold_ = p.get<double>("hit_threshold");
  score_threshold_ = p.get<double>("score_threshold");
  stride_ = int(p.get<std::int64_t>("win_stride"));
  scale_ = p.get<double>("scale");
  group_threshold_ = int(p.get<std::int64_t>("group_threshold"));
  tighten_ = p.get<bool>("tighten");
  class_id_ = int(p.get<std::int64_t>("class_id"));
  hog_ = cv::HOGDescriptor();  // 64x128 window, 8x8 cells, 16x16 blocks, 9 bins
  hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  return OkStatus();
}

ResizeSpec HogPeople::input_spec() const {
  ResizeSpec s;
  s.fit = Fit::kHeight;
  s.height = input_height_;
  s.max_width = max_width_;
  return s;
}

Result<std::vector<Box>> HogPeople::detect(const cv::Mat& input) {
  if (input.empty()) return std::vector<Box>{};
  const cv::Size win = hog_.winSize;
  int b = int(std::lround(border_ * input.rows));
  // Pad to at least one window, plus the border on every side.
  const int extra_x = std::max(0, win.width - (input.cols + 2 * b));
  const int extra_y = std::max(0, win.height - (input.rows + 2 * b));
  cv::Mat padded;
  cv::copyMakeBorder(input, padded, b, b + extra_y, b, b + extra_x, cv::BORDER_REPLICATE);

  std::vector<cv::Rect> found;
  std::vector<double> weights;
  hog_.detectMultiScale(padded, found, weights, hit_threshold_, cv::Size(stride_, stride_), cv::Size(0, 0), scale_,
                        group_threshold_, false);
  std::vector<Box> out;
  out.reserve(found.size());
  for (std::size_t i = 0; i < found.size(); ++i) {
    const double w = i < weights.size() ? weights[i] : 0.0;
    if (w < score_threshold_) continue;
    const cv::Rect& r = found[i];
    Box box;
    box.left = r.x - b;
    box.top = r.y - b;
    box.right = r.x + r.width - b;
    box.bottom = r.y + r.height - b;
    if (tighten_) {
      const double dy = r.height / 8.0, dx = r.width / 4.0;
      box.top += dy;
      box.bottom -= dy;
      box.left += dx;
      box.right -= dx;
    }
    // Cut to the input (the padding is not image content).
    box.left = std::clamp(box.left, 0.0, double(input.cols));
    box.right = std::clamp(box.right, 0.0, double(input.cols));
    box.top = std::clamp(box.top, 0.0, double(input.rows));
    box.bottom = std::clamp(box.bottom, 0.0, double(input.rows));
    if (!(box.width() > 0 && box.height() > 0)) continue;
    box.score = static_cast<float>(w);
    box.class_id = class_id_;
    out.push_back(box);
  }
  return out;
}

}  // namespace mcdt::vision
