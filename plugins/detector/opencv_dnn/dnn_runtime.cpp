#include "dnn_runtime.hpp"

#include <algorithm>

namespace mcdt::vision {

namespace {

const std::vector<std::pair<std::string, int>>& backend_names() {
  static const std::vector<std::pair<std::string, int>> names = {
      {"default", cv::dnn::DNN_BACKEND_OPENCV}, {"opencv", cv::dnn::DNN_BACKEND_OPENCV},
      {"cuda", cv::dnn::DNN_BACKEND_CUDA}};
  return names;
}

const std::vector<std::pair<std::string, int>>& target_names() {
  static const std::vector<std::pair<std::string, int>> names = {
      {"cpu", cv::dnn::DNN_TARGET_CPU}, {"opencl", cv::dnn::DNN_TARGET_OPENCL},
      {"opencl_fp16", cv::dnn::DNN_TARGET_OPENCL_FP16}, {"cuda", cv::dnn::DNN_TARGET_CUDA},
      {"cuda_fp16", cv::dnn::DNN_TARGET_CUDA_FP16}};
  return names;
}

std::string name_of(const std::vector<std::pair<std::string, int>>& names, int id, std::size_t first) {
  for (std::size_t i = first; i < names.size(); ++i)
    if (names[i].second == id) return names[i].first;
  return "#" + std::to_string(id);
}

}  // namespace

std::string available_dnn_devices() {
  std::string s;
  for (const auto& [b, t] : cv::dnn::getAvailableBackends())
    s += (s.empty() ? "" : ", ") + name_of(backend_names(), b, 1) + "/" + name_of(target_names(), t, 0);
  return s.empty() ? "none" : s;
}

Result<DnnDevice> select_dnn_device(const std::string& backend, const std::string& target) {
  auto find = [](const auto& names, const std::string& n) {
    return std::find_if(names.begin(), names.end(), [&](const auto& p) { return p.first == n; });
  };
  auto b = find(backend_names(), backend);
  if (b == backend_names().end())
    return InvalidArgument("parameter `backend`: unknown '" + backend + "' (expected default, opencv or cuda)");
  auto t = find(target_names(), target);
  if (t == target_names().end())
    return InvalidArgument("parameter `target`: unknown '" + target +
                           "' (expected cpu, opencl, opencl_fp16, cuda or cuda_fp16)");
  const auto available = cv::dnn::getAvailableBackends();
  const bool ok = std::any_of(available.begin(), available.end(),
                              [&](const auto& p) { return p.first == b->second && p.second == t->second; });
  if (!ok)
    return FailedPrecondition("backend '" + backend + "' / target '" + target + "' is not available in this OpenCV build (" +
                       cv::getVersionString() + "); available: " + available_dnn_devices() +
                       ". CUDA needs OpenCV built with CUDA and cuDNN (docs/vision.md)");
  return DnnDevice{b->second, t->second, name_of(backend_names(), b->second, 1) + "/" + t->first};
}

cv::Mat make_blob(const cv::Mat& bgr, const BlobOptions& o) {
  cv::Mat blob = cv::dnn::blobFromImage(bgr, o.scale, cv::Size(), o.mean, o.swap_rb, false, CV_32F);
  if (o.std != cv::Scalar(1, 1, 1)) {
    const int plane = blob.size[2] * blob.size[3];
    for (int c = 0; c < blob.size[1]; ++c) {
      cv::Mat channel(1, plane, CV_32F, blob.ptr<float>(0, c));
      channel *= 1.0 / o.std[c];
    }
  }
  return blob;
}

}  // namespace mcdt::vision
