#include <mcdt/plugin.hpp>

#include "spbc_node.hpp"

MCDT_PLUGIN("spbc", "Self-pose bias correction (METHOD.md Step 10, after Whitacre et al. 2009)") {
  plugin.add<mcdt::nodes::SpbcNode>();
}
