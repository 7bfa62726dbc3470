#include <mcdt/plugin.hpp>

#include "hog_people.hpp"

MCDT_PLUGIN("hog_people", "OpenCV's pretrained HOG people detector on the ROI (CPU)") {
  plugin.add<mcdt::DetectorNode<mcdt::vision::HogPeople>>();
}
