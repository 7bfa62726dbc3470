#include <mcdt/plugin.hpp>

#include "video_writer_node.hpp"

MCDT_PLUGIN("video_writer", "Annotated video of what each robot's camera saw and its pipeline made of it") {
  plugin.add<mcdt::nodes::VideoWriterNode>();
}
