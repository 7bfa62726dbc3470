#include <mcdt/plugin.hpp>

#include "video_source.hpp"

MCDT_PLUGIN("video", "Frames from a video file or camera, with camera info and a pose log") {
  plugin.add<mcdt::vision::VideoSource>();
}
