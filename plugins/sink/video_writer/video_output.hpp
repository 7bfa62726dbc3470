#pragma once
/// \file
/// One robot's annotated frames on disk: an MJPG .avi through cv::VideoWriter (Debian's
/// OpenCV writes and reads it back with its built-in MJPEG codec, no FFmpeg plugin
/// needed), or numbered PNGs in a folder.

#include <cstdint>
#include <string>

#include <opencv2/core/mat.hpp>
#include <opencv2/videoio.hpp>

#include <mcdt/status.hpp>

namespace mcdt::nodes {

enum class VideoFormat { kAvi, kPng };

class VideoOutput {
 public:
  /// `stem`: the path without extension, e.g. "out/robot1" (-> out/robot1.avi, or
  /// out/robot1/frame_000001.png). Nothing is opened before the first frame.
  VideoOutput(std::string stem, VideoFormat format, double fps) : stem_(std::move(stem)), format_(format), fps_(fps) {}

  /// Appends a BGR8 frame. The first one fixes the size; a later one of another size is
  /// resized to it (a video has one size). Unavailable naming the file when it cannot be
  /// opened or written.
  Status write(const cv::Mat& bgr);
  void close();

  std::uint64_t frames() const { return frames_; }
  /// The .avi file or the PNG folder.
  std::string target() const { return format_ == VideoFormat::kAvi ? stem_ + ".avi" : stem_; }

 private:
  Status open(const cv::Size& size);

  std::string stem_;
  VideoFormat format_;
  double fps_;
  cv::VideoWriter writer_;
  cv::Size size_;
  std::uint64_t frames_ = 0;
};

}  // namespace mcdt::nodes
