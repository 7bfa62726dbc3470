#include "mcdt/vision/encoding.hpp"

#include <opencv2/imgproc.hpp>

namespace mcdt::vision {

Status to_bgr8(const cv::Mat& in, const std::string& encoding, cv::Mat& out) {
  if (encoding == "bgr8" || encoding.empty()) {
    if (in.type() != CV_8UC3) return InvalidArgument("frame says bgr8 but the image is not 8-bit, 3 channels");
    out = in;
  } else if (encoding == "rgb8") {
    if (in.type() != CV_8UC3) return InvalidArgument("frame says rgb8 but the image is not 8-bit, 3 channels");
    cv::cvtColor(in, out, cv::COLOR_RGB2BGR);
  } else if (encoding == "mono8") {
    if (in.type() != CV_8UC1) return InvalidArgument("frame says mono8 but the image is not 8-bit, 1 channel");
    cv::cvtColor(in, out, cv::COLOR_GRAY2BGR);
  } else {
    return InvalidArgument("unsupported frame encoding '" + encoding + "': expected bgr8, rgb8 or mono8");
  }
  return OkStatus();
}

}  // namespace mcdt::vision
