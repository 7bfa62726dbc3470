#include <mcdt/plugin.hpp>

#include "opencv_dnn.hpp"

MCDT_PLUGIN("opencv_dnn", "Any OpenCV-DNN detector (Caffe SSD, ONNX SSD / YOLO, NanoDet) on the ROI") {
  plugin.add<mcdt::DetectorNode<mcdt::vision::OpenCvDnn>>();
}
