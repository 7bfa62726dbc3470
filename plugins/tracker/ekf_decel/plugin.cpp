#include <mcdt/plugin.hpp>

#include "ekf_decel_node.hpp"

MCDT_PLUGIN("ekf_decel", "EKF person tracker with the exponentially decelerating model and out-of-sequence fusion") {
  plugin.add<mcdt::nodes::EkfDecelNode>();
}
