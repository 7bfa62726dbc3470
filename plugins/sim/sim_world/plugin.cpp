#include <mcdt/plugin.hpp>

#include "sim_world_node.hpp"

MCDT_PLUGIN("sim_world", "Simulated world: a person and N drones with cameras and biased self-poses") {
  plugin.add<mcdt::sim::SimWorldNode>();
}
