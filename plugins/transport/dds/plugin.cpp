#include <mcdt/plugin.hpp>

#include "dds_bridge_node.hpp"

MCDT_PLUGIN("dds", "Robots in separate processes: Eclipse Cyclone DDS bridges for measurements and self-poses") {
  plugin.add<mcdt::transport::dds::DdsMeasurementBridge>();
  plugin.add<mcdt::transport::dds::DdsPoseBridge>();
}
