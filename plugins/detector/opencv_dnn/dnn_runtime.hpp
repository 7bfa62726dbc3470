#pragma once
/// \file
/// What opencv_dnn needs around cv::dnn::Net: choosing the backend / target it runs on
/// (refusing one this OpenCV build cannot run) and turning a BGR input into a blob.

#include <string>
#include <utility>
#include <vector>

#include <opencv2/dnn.hpp>

#include <mcdt/status.hpp>

namespace mcdt::vision {

/// A cv::dnn backend + target pair, with the names the parameters use.
struct DnnDevice {
  int backend = cv::dnn::DNN_BACKEND_OPENCV;
  int target = cv::dnn::DNN_TARGET_CPU;
  std::string name = "opencv/cpu";
};

/// Backend names: default (= opencv), opencv, cuda. Target names: cpu, opencl,
/// opencl_fp16, cuda, cuda_fp16. Error when a name is unknown or the pair is not in
/// cv::dnn::getAvailableBackends() of this OpenCV build (the message lists what is).
Result<DnnDevice> select_dnn_device(const std::string& backend, const std::string& target);

/// "opencv/cpu, cuda/cuda, ..." from getAvailableBackends().
std::string available_dnn_devices();

/// The blob of a BGR8 input: per channel ((pixel - mean) * scale) / std, NCHW float32, RGB
/// channel order when swap_rb (mean and std are then given in RGB order too).
struct BlobOptions {
  cv::Scalar mean{0, 0, 0};
  cv::Scalar std{1, 1, 1};
  double scale = 1.0;
  bool swap_rb = false;
};
cv::Mat make_blob(const cv::Mat& bgr, const BlobOptions& options);

}  // namespace mcdt::vision
