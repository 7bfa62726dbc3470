#pragma once
/// \file
/// Frame: one camera image. The cv::Mat is shared, never modified after publishing.

#include <string>

#include <opencv2/core/mat.hpp>

#include "mcdt/message_type.hpp"

namespace mcdt {

struct Frame {
  cv::Mat image;                 ///< full-resolution image; BGR8 unless `encoding` says otherwise
  std::string encoding = "bgr8"; ///< "bgr8", "rgb8" or "mono8"
  std::string camera_id;         ///< which camera took it (matches CameraInfo::camera_id)
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::Frame, "mcdt.Frame", 1);
