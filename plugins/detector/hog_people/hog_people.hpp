#pragma once

#include <vector>

#include <opencv2/objdetect.hpp>

#include <mcdt/detector.hpp>

namespace mcdt::vision {

/// OpenCV's pretrained Dalal-Triggs people detector (HOG + linear SVM,
/// cv::HOGDescriptor::getDefaultPeopleDetector), the default real detector on a CPU.
///
/// Its window is 64x128 px and the person inside a positive window is about 96 px tall
/// (16 px margins above and below). The ROI is therefore resized keeping its aspect ratio
/// so that its height becomes `input_height` (default 256 px), then padded by
/// `border` x height on every side (edge replicated) so that a person touching the ROI's
/// edges still fits a window with its margins. With the defaults a person is found when
/// it spans at least ~96/256 = 38 % of the ROI's height (comfortably from 50 %); the
/// multi-scale scan (`scale`) finds larger ones up to the padded input. For the
/// whole-frame baseline the whole image is shrunk to the same height: a person below
/// 38 % of the image height is then lost, which is the point of active ROIs.
///
///   - name: detector
///     plugin: hog_people
///     params: {input_height: 256}
///     inputs:
///       image: camera.image
///       roi: {from: roi.roi, feedback: true, max_staleness_ms: 2000}
class HogPeople : public Detector {
 public:
  static constexpr const char* kTypeName = "hog_people";
  static constexpr const char* kDoc =
      "OpenCV's pretrained Dalal-Triggs HOG people detector on the ROI, resized to input_height.";
  static std::vector<ParamSpec> params();

  Status open(const Params& params, const NodeContext& context) override;
  ResizeSpec input_spec() const override;
  Result<std::vector<Box>> detect(const cv::Mat& input) override;

 private:
  cv::HOGDescriptor hog_;
  int input_height_ = 256;
  int max_width_ = 2048;
  double border_ = 0.125;
  double hit_threshold_ = 0.0;
  double score_threshold_ = 0.0;
  int stride_ = 8;
  double scale_ = 1.05;
  int group_threshold_ = 2;
  bool tighten_ = true;
  int class_id_ = 15;
};

}  // namespace mcdt::vision
