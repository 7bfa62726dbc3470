#include "video_output.hpp"

#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fs = std::filesystem;

namespace mcdt::nodes {

Status VideoOutput::open(const cv::Size& size) {
  size_ = size;
  if (format_ == VideoFormat::kPng) {
    std::error_code ec;
    fs::create_directories(stem_, ec);
    if (ec) return Unavailable("video_writer: cannot create " + stem_ + ": " + ec.message());
    return OkStatus();
  }
  // CAP_OPENCV_MJPEG: OpenCV's own AVI/MJPEG writer, present in every build.
  if (!writer_.open(target(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, size_, true))
    return Unavailable("video_writer: cannot open " + target() + " for writing (MJPG, " + std::to_string(size.width) +
                       "x" + std::to_string(size.height) + ")");
  return OkStatus();
}

Status VideoOutput::write(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return InvalidArgument("video_writer: frame is not a BGR8 image");
  if (frames_ == 0 && size_.area() == 0) MCDT_RETURN_IF_ERROR(open(bgr.size()));
  cv::Mat out = bgr;
  if (bgr.size() != size_) cv::resize(bgr, out, size_, 0, 0, cv::INTER_AREA);
  ++frames_;
  if (format_ == VideoFormat::kAvi) {
    writer_.write(out);
    return OkStatus();
  }
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(frames_));
  const std::string file = (fs::path(stem_) / name).string();
  if (!cv::imwrite(file, out)) return Unavailable("video_writer: cannot write " + file);
  return OkStatus();
}

void VideoOutput::close() {
  if (writer_.isOpened()) writer_.release();
}

}  // namespace mcdt::nodes
