#include <mcdt/plugin.hpp>

#include "sim_camera_node.hpp"

MCDT_PLUGIN("sim_camera", "Renders the simulated world into camera frames (ground, sky, a pedestrian)") {
  plugin.add<mcdt::sim::SimCameraNode>();
}
