#include <mcdt/plugin.hpp>

#include "formation_node.hpp"

MCDT_PLUGIN("formation", "Formation behaviour: distance, altitude, heading to the person; teammate avoidance") {
  plugin.add<mcdt::control::FormationNode>();
}
