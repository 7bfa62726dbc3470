#pragma once
/// \file
/// A Frame's pixels as BGR8, whatever its `encoding` ("bgr8", "rgb8", "mono8"): what
/// detectors and the video_writer sink work on.

#include <string>

#include <opencv2/core/mat.hpp>

#include "mcdt/status.hpp"

namespace mcdt::vision {

/// `out` shares `in`'s pixels for bgr8 (or an empty encoding), else is a converted copy.
/// InvalidArgument when the encoding is unknown or the Mat's type does not match it.
Status to_bgr8(const cv::Mat& in, const std::string& encoding, cv::Mat& out);

}  // namespace mcdt::vision
