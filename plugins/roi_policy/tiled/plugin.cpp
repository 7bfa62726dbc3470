#include <mcdt/plugin.hpp>

#include "tiled_roi.hpp"

MCDT_PLUGIN("tiled", "Exhaustive tiled search at native resolution (the SAHI-style baseline)") {
  plugin.add<mcdt::vision::TiledRoiNode>();
}
