#include <mcdt/plugin.hpp>

#include "active_roi_node.hpp"

MCDT_PLUGIN("active_roi", "Active ROI from the predicted track (paper Eqs. 1-2)") {
  plugin.add<mcdt::nodes::ActiveRoiNode>();
}
