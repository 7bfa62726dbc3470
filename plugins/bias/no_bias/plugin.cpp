#include <mcdt/plugin.hpp>

#include "no_bias_node.hpp"

MCDT_PLUGIN("no_bias", "Bias policy that always publishes a zero offset (No-SPBC ablation)") {
  plugin.add<mcdt::nodes::NoBiasNode>();
}
