#pragma once
/// \file
/// Exhaustive tiling of an image at native resolution (the SAHI-style baseline).
///
/// Along each axis, n = ceil((size - tile) / (tile * (1 - overlap))) + 1 tiles are spread
/// evenly from 0 to size - tile, so neighbours overlap by at least `overlap` of a tile
/// and every pixel is covered; the last tile ends exactly at the image border. An image
/// smaller than a tile along an axis gets one tile of the image's size there.

#include <vector>

#include "mcdt/messages/roi.hpp"
#include "mcdt/status.hpp"

namespace mcdt::vision {

struct TilingOptions {
  int tile_width = 300;
  int tile_height = 300;
  double overlap = 0.2;  ///< fraction of a tile shared with the neighbour, [0, 0.9]
};

/// Tiles row by row (origin kFixed). InvalidArgument on non-positive sizes or an overlap
/// outside [0, 0.9].
Result<std::vector<RegionOfInterest>> tile_image(int image_width, int image_height, const TilingOptions& options);

/// Number of tiles per axis for `size` pixels (what tile_image lays out).
int tiles_along(int size, int tile, double overlap);

}  // namespace mcdt::vision
