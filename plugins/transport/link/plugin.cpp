#include <mcdt/plugin.hpp>

#include "link_node.hpp"

MCDT_PLUGIN("link", "In-process links between robots with latency, jitter, loss and fault injection") {
  plugin.add<mcdt::transport::MeasurementLink>();
  plugin.add<mcdt::transport::PoseLink>();
}
