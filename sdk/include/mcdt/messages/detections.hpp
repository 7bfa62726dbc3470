#pragma once
/// \file
/// Detections: the boxes a detector found in one frame, in full-image pixels.
///
/// An empty box list means "the detector ran on this frame and found nothing". A
/// detector that did not run (busy, no ROI) publishes nothing and returns
/// Outcome::kDidNotRun, which the engine counts; NND statistics depend on the difference.

#include <vector>

#include "mcdt/message_type.hpp"
#include "mcdt/messages/roi.hpp"

namespace mcdt {

struct Box {
  double left = 0, top = 0, right = 0, bottom = 0;  ///< full-image pixels, right/bottom exclusive
  float score = 0.f;
  int class_id = 0;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

struct Detections {
  std::vector<Box> boxes;
  RegionOfInterest roi;  ///< the region the detector looked at (full-image pixels)
  int image_width = 0;
  int image_height = 0;
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::Detections, "mcdt.Detections", 1);
