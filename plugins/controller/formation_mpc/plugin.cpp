#include <mcdt/plugin.hpp>

#include "formation_mpc_node.hpp"

MCDT_PLUGIN("formation_mpc", "Formation controller of the paper: MPC on a double integrator, teammate repulsion, bearing spread") {
  plugin.add<mcdt::control::FormationMpcNode>();
}
