#pragma once
/// \file
/// RegionsOfInterest: several regions the detector should look at in one frame (the
/// tiles of an exhaustive search, or several tracks' ROIs).
///
/// A detector node (mcdt/detector.hpp) that receives this on its optional `rois` port
/// runs its detector once per region and merges the boxes of all regions with NMS before
/// it publishes one Detections for the frame. The `roi` of that Detections is then the
/// bounding rectangle of all regions (origin of the first region).

#include <vector>

#include "mcdt/message_type.hpp"
#include "mcdt/messages/roi.hpp"

namespace mcdt {

struct RegionsOfInterest {
  std::vector<RegionOfInterest> regions;  ///< full-image pixels; empty list: whole image
  int image_width = 0;                    ///< the image size the regions were laid out for
  int image_height = 0;                   ///< (0: unknown)
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::RegionsOfInterest, "mcdt.RoiSet", 1);
