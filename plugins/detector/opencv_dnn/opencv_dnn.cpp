#include "opencv_dnn.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <mcdt/vision/boxes.hpp>

namespace mcdt::vision {

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

Status check_file(const std::string& path, const char* param) {
  std::error_code ec;
  if (path.empty())
    return InvalidArgument(std::string("parameter `") + param +
                           "` is empty: give the model file (a Caffe .caffemodel with `config` = its .prototxt, "
                           "or an .onnx file)");
  if (!std::filesystem::exists(path, ec))
    return NotFound(std::string("model file '") + path + "' (parameter `" + param +
                    "`) does not exist; paths are relative to the working directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) return NotFound(std::string("model file '") + path + "' (parameter `" + param + "`) cannot be read");
  return OkStatus();
}
}  // namespace

std::vector<ParamSpec> OpenCvDnn::params() {
  return {
      ParamSpec::String("model")
          .doc("model weights (required): .caffemodel, .onnx, or any file cv::dnn::readNet reads"),
      ParamSpec::String("config").def("").doc("network description: Caffe .prototxt (empty for ONNX)"),
      ParamSpec::String("decoder").def("auto").one_of({"auto", "ssd", "yolov5", "yolov8"})
          .doc("output layout: ssd [1,1,N,7], yolov5 [1,N,5+C], yolov8 [1,4+C,N]; auto picks by shape"),
      ParamSpec::Int("input_width").def(300).range(16.0, 4096.0).doc("network input width, px"),
      ParamSpec::Int("input_height").def(300).range(16.0, 4096.0).doc("network input height, px"),
      ParamSpec::String("fit").def("stretch").one_of({"stretch", "letterbox"})
          .doc("ROI -> input: stretch (SSD, as trained) or letterbox (YOLO, aspect kept, padded with 114)"),
      ParamSpec::DoubleList("mean").def({104.0, 117.0, 123.0}).range(-1e4, 1e4).length(3)
          .doc("per-channel mean subtracted, in the blob's channel order (paper SSD: 104, 117, 123 BGR)"),
      ParamSpec::Double("scale").def(1.0).range(1e-9, 1e4)
          .doc("multiplier after mean subtraction (YOLO: 1/255 = 0.00392157)"),
      ParamSpec::Bool("swap_rb").def(false).doc("feed RGB instead of BGR (most ONNX/YOLO models)"),
      ParamSpec::IntList("person_class_ids").def({15}).range(-1, 1e6)
          .doc("classes kept (VOC SSD person: 15, COCO YOLO person: 0); empty list: all classes"),
      ParamSpec::Double("score_threshold").def(0.3).range(0.0, 1.0).doc("minimum confidence (paper: 0.3)"),
      ParamSpec::Double("nms_iou").def(0.45).range(0.0, 1.0)
          .doc("IoU above which a lower-scoring box of the same class is suppressed (1: no NMS)"),
      ParamSpec::Bool("yolo_normalized").def(false).doc("YOLO boxes are in [0, 1] rather than input pixels"),
      ParamSpec::Int("output_class_id").def(-1).range(-1.0, 1e6)
          .doc("write this class id on every box (-1: keep the model's)"),
      ParamSpec::String("backend").def("default").one_of({"default", "opencv", "cuda"})
          .doc("cv::dnn backend; cuda falls back to opencv (with a warning) where OpenCV has no CUDA"),
      ParamSpec::String("target").def("cpu").one_of({"cpu", "cuda", "cuda_fp16", "opencl"}).doc("cv::dnn target"),
  };
}

Status OpenCvDnn::open(const Params& p, const NodeContext& ctx) {
  model_ = p.get<std::string>("model");
  const std::string config = p.get<std::string>("config");
  MCDT_RETURN_IF_ERROR(check_file(model_, "model"));
  const std::string ext = lower_ext(model_);
  if (ext == ".caffemodel" && config.empty())
    return InvalidArgument("model '" + model_ + "' is a Caffe model: set `config` to its deploy .prototxt");
  if (!config.empty()) MCDT_RETURN_IF_ERROR(check_file(config, "config"));

  try {
    net_ = cv::dnn::readNet(model_, config);
  } catch (const cv::Exception& e) {
    return InvalidArgument("cannot load model '" + model_ + "'" + (config.empty() ? "" : " with config '" + config + "'") +
                           ": expected a Caffe .prototxt + .caffemodel, an ONNX file or another format "
                           "cv::dnn::readNet reads (OpenCV says: " + e.err + ")");
  }
  if (net_.empty()) return InvalidArgument("model '" + model_ + "' loaded as an empty network");

  // Backend and target.
  const std::string backend = p.get<std::string>("backend"), target = p.get<std::string>("target");
  int be = cv::dnn::DNN_BACKEND_DEFAULT, tg = cv::dnn::DNN_TARGET_CPU;
  if (backend == "opencv") be = cv::dnn::DNN_BACKEND_OPENCV;
  if (backend == "cuda") be = cv::dnn::DNN_BACKEND_CUDA;
  if (target == "cuda") tg = cv::dnn::DNN_TARGET_CUDA;
  if (target == "cuda_fp16") tg = cv::dnn::DNN_TARGET_CUDA_FP16;
  if (target == "opencl") tg = cv::dnn::DNN_TARGET_OPENCL;
  bool available = false;
  for (const auto& bt : cv::dnn::getAvailableBackends())
    if ((bt.first == be || be == cv::dnn::DNN_BACKEND_DEFAULT) && bt.second == tg) available = true;
  if (!available) {
    std::cerr << "[opencv_dnn] " << ctx.node_name << ": backend '" << backend << "' / target '" << target
              << "' not available in this OpenCV build; using opencv/cpu\n";
    be = cv::dnn::DNN_BACKEND_OPENCV;
    tg = cv::dnn::DNN_TARGET_CPU;
  }
  net_.setPreferableBackend(be);
  net_.setPreferableTarget(tg);
  backend_used_ = (be == cv::dnn::DNN_BACKEND_CUDA ? std::string("cuda") : std::string("opencv")) + "/" +
                  (tg == cv::dnn::DNN_TARGET_CPU ? "cpu" : target);

  spec_ = ResizeSpec{};
  spec_.width = int(p.get<std::int64_t>("input_width"));
  spec_.height = int(p.get<std::int64_t>("input_height"));
  spec_.fit = p.get<std::string>("fit") == "letterbox" ? Fit::kLetterbox : Fit::kStretch;
  const auto& m = p.get<std::vector<double>>("mean");
  mean_ = cv::Scalar(m.at(0), m.at(1), m.at(2));
  scale_ = p.get<double>("scale");
  swap_rb_ = p.get<bool>("swap_rb");
  decode_ = DecodeOptions{};
  decode_.input_width = spec_.width;
  decode_.input_height = spec_.height;
  decode_.score_threshold = float(p.get<double>("score_threshold"));
  decode_.yolo_normalized = p.get<bool>("yolo_normalized");
  decode_.class_ids.clear();
  for (std::int64_t c : p.get<std::vector<std::int64_t>>("person_class_ids")) decode_.class_ids.push_back(int(c));
  nms_iou_ = p.get<double>("nms_iou");
  output_class_id_ = int(p.get<std::int64_t>("output_class_id"));
  auto dec = parse_decoder(p.get<std::string>("decoder"));
  if (!dec) return dec.status();

  // One dry run: checks that the net runs on this input size and that its output fits.
  out_names_ = net_.getUnconnectedOutLayersNames();
  cv::Mat out;
  try {
    cv::Mat blank(spec_.height, spec_.width, CV_8UC3, cv::Scalar(114, 114, 114));
    net_.setInput(cv::dnn::blobFromImage(blank, scale_, cv::Size(), mean_, swap_rb_, false, CV_32F));
    out = net_.forward();
  } catch (const cv::Exception& e) {
    return InvalidArgument("model '" + model_ + "' does not run on a " + std::to_string(spec_.width) + "x" +
                           std::to_string(spec_.height) +
                           " BGR input (check input_width / input_height against the model; OpenCV says: " + e.err +
                           ")");
  }
  auto resolved = resolve_decoder(*dec, out);
  if (!resolved) return resolved.status().with_context("model '" + model_ + "'");
  decoder_ = *resolved;
  return OkStatus();
}

Result<std::vector<Box>> OpenCvDnn::detect(const cv::Mat& input) {
  cv::Mat out;
  try {
    // input is already input_width x input_height (the node resized the ROI).
    net_.setInput(cv::dnn::blobFromImage(input, scale_, cv::Size(), mean_, swap_rb_, false, CV_32F));
    out = net_.forward();
  } catch (const cv::Exception& e) {
    return Internal("model '" + model_ + "': forward failed: " + e.err);
  }
  auto boxes = decode(decoder_, out, decode_);
  if (!boxes) return boxes.status().with_context("model '" + model_ + "'");
  std::vector<Box> kept = nms_iou_ < 1.0 ? nms(std::move(*boxes), nms_iou_, true) : std::move(*boxes);
  if (output_class_id_ >= 0)
    for (Box& b : kept) b.class_id = output_class_id_;
  return kept;
}

}  // namespace mcdt::vision
