#include <mcdt/plugin.hpp>

#include "sim_ssd_node.hpp"

MCDT_PLUGIN("sim_ssd", "Simulated SSD300 person detector with the paper's noise characterisation") {
  plugin.add<mcdt::sim::SimSsdNode>();
}
