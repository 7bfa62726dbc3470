#pragma once
/// \file
/// RegionOfInterest: the part of the image the detector should look at next.

#include "mcdt/message_type.hpp"

namespace mcdt {

struct RegionOfInterest {
  /// Why this region was chosen: from a track, a fallback (whole image), fixed, or a
  /// search window (no track to follow).
  enum class Origin { kTrack, kFallback, kFixed, kFullFrame, kSearch };
  double x = 0, y = 0, width = 0, height = 0;  ///< full-image pixels, top-left origin
  Origin origin = Origin::kFullFrame;
  bool empty() const { return !(width > 0 && height > 0); }
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::RegionOfInterest, "mcdt.Roi", 1);
