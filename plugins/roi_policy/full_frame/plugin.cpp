#include <mcdt/plugin.hpp>

#include "full_frame_node.hpp"

MCDT_PLUGIN("full_frame", "ROI policy: always the whole image (the paper's No AS-ROI ablation)") {
  plugin.add<mcdt::nodes::FullFrameNode>();
}
