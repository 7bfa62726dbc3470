#include <mcdt/plugin.hpp>

#include "box_to_world_node.hpp"

MCDT_PLUGIN("box_to_world", "Person boxes -> world measurements with covariance (METHOD.md Step 1b)") {
  plugin.add<mcdt::nodes::BoxToWorldNode>();
}
