#include <mcdt/plugin.hpp>

#include "fixed_crop_node.hpp"

MCDT_PLUGIN("fixed_crop", "ROI policy: a fixed crop of the image") {
  plugin.add<mcdt::nodes::FixedCropNode>();
}
