#include "mcdt/vision/tiling.hpp"

#include <algorithm>
#include <cmath>

namespace mcdt::vision {

int tiles_along(int size, int tile, double overlap) {
  if (size <= tile) return 1;
  const double stride = tile * (1.0 - overlap);
  return static_cast<int>(std::ceil((size - tile) / stride - 1e-9)) + 1;
}

Result<std::vector<RegionOfInterest>> tile_image(int w, int h, const TilingOptions& o) {
  if (w <= 0 || h <= 0) return InvalidArgument("tile_image: image size must be positive");
  if (o.tile_width <= 0 || o.tile_height <= 0) return InvalidArgument("tile_image: tile size must be positive");
  if (!(o.overlap >= 0.0 && o.overlap <= 0.9)) return InvalidArgument("tile_image: overlap must be in [0, 0.9]");
  const int nx = tiles_along(w, o.tile_width, o.overlap), ny = tiles_along(h, o.tile_height, o.overlap);
  const int tw = std::min(w, o.tile_width), th = std::min(h, o.tile_height);
  auto pos = [](int i, int n, int size, int tile) -> int {
    if (n <= 1) return 0;
    // Evenly spread integer origins, first at 0 and last at size - tile.
    return static_cast<int>(std::lround(double(i) * (size - tile) / (n - 1)));
  };
  std::vector<RegionOfInterest> out;
  out.reserve(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      out.push_back(RegionOfInterest{double(pos(i, nx, w, tw)), double(pos(j, ny, h, th)), double(tw), double(th),
                                     RegionOfInterest::Origin::kFixed});
  return out;
}

}  // namespace mcdt::vision
