#include "opencv_dnn.hpp"

#include "nanodet_decoder.hpp"
#include "nanodet_model.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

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
          .doc("model weights (required): .caffemodel, .onnx, or any file cv::dnn::readNet reads; "
               "cache:<file> = <file> in the model cache (scripts/fetch_nanodet.sh)"),
      ParamSpec::String("config").def("").doc("network description: Caffe .prototxt (empty for ONNX)"),
      ParamSpec::String("decoder").def("auto").one_of({"auto", "ssd", "yolov5", "yolov8", "nanodet"})
          .doc("output layout: ssd [1,1,N,7], yolov5 [1,N,5+C], yolov8 [1,4+C,N], nanodet (per stride [1,N,C] "
               "scores + [1,N,4(reg_max+1)] distributions); auto picks by shape"),
      ParamSpec::Int("input_width").def(300).range(16.0, 4096.0).doc("network input width, px"),
      ParamSpec::Int("input_height").def(300).range(16.0, 4096.0).doc("network input height, px"),
      ParamSpec::String("fit").def("stretch").one_of({"stretch", "letterbox"})
          .doc("ROI -> input: stretch (SSD, as trained) or letterbox (YOLO, aspect kept, padded with 114)"),
      ParamSpec::DoubleList("mean").def({104.0, 117.0, 123.0}).range(-1e4, 1e4).length(3)
          .doc("per-channel mean subtracted, in the blob's channel order (paper SSD: 104, 117, 123 BGR)"),
      ParamSpec::Double("scale").def(1.0).range(1e-9, 1e4)
          .doc("multiplier after mean subtraction (YOLO: 1/255 = 0.00392157)"),
      ParamSpec::DoubleList("std").def({1.0, 1.0, 1.0}).range(1e-6, 1e4).length(3)
          .doc("per-channel divisor after the scale, in the blob's channel order (NanoDet: 57.375, 57.12, 58.395)"),
      ParamSpec::Bool("swap_rb").def(false).doc("feed RGB instead of BGR (most ONNX/YOLO models)"),
      ParamSpec::IntList("person_class_ids").def({15}).range(-1, 1e6)
          .doc("classes kept (VOC SSD person: 15, COCO YOLO / NanoDet person: 0); empty list: all classes"),
      ParamSpec::Double("score_threshold").def(0.3).range(0.0, 1.0).doc("minimum confidence (paper: 0.3)"),
      ParamSpec::Double("nms_iou").def(0.45).range(0.0, 1.0)
          .doc("IoU above which a lower-scoring box of the same class is suppressed (1: no NMS)"),
      ParamSpec::Bool("yolo_normalized").def(false).doc("YOLO boxes are in [0, 1] rather than input pixels"),
      ParamSpec::Int("nanodet_reg_max").def(10).range(1.0, 64.0)
          .doc("NanoDet: bins per box side minus one (NanoDet-m 416: 10, NanoDet-Plus: 7)"),
      ParamSpec::Double("nanodet_center_offset").def(0.5).range(0.0, 1.0)
          .doc("NanoDet: cell centre at (index + offset) * stride (NanoDet 0.x / GFL: 0.5, NanoDet-Plus: 0)"),
      ParamSpec::Int("output_class_id").def(-1).range(-1.0, 1e6)
          .doc("write this class id on every box (-1: keep the model's)"),
      ParamSpec::String("backend").def("default").one_of({"default", "opencv", "cuda"})
          .doc("cv::dnn backend (default = opencv); one this OpenCV build lacks fails at open()"),
      ParamSpec::String("target").def("cpu").one_of({"cpu", "opencl", "opencl_fp16", "cuda", "cuda_fp16"})
          .doc("cv::dnn target; must be available for the backend (cuda needs backend cuda)"),
  };
}

Status OpenCvDnn::open(const Params& p, const NodeContext&) {
  model_ = resolve_model_path(p.get<std::string>("model"));
  const std::string config = resolve_model_path(p.get<std::string>("config"));
  MCDT_RETURN_IF_ERROR(check_file(model_, "model"));
  const std::string ext = lower_ext(model_);
  if (ext == ".caffemodel" && config.empty())
    return InvalidArgument("model '" + model_ + "' is a Caffe model: set `config` to its deploy .prototxt");
  if (!config.empty()) MCDT_RETURN_IF_ERROR(check_file(config, "config"));
  auto device = select_dnn_device(p.get<std::string>("backend"), p.get<std::string>("target"));
  if (!device) return device.status().with_context("model '" + model_ + "'");

  try {
    net_ = cv::dnn::readNet(model_, config);
  } catch (const cv::Exception& e) {
    return InvalidArgument("cannot load model '" + model_ + "'" + (config.empty() ? "" : " with config '" + config + "'") +
                           ": expected a Caffe .prototxt + .caffemodel, an ONNX file or another format "
                           "cv::dnn::readNet reads (OpenCV says: " + e.err + ")");
  }
  if (net_.empty()) return InvalidArgument("model '" + model_ + "' loaded as an empty network");
  net_.setPreferableBackend(device->backend);
  net_.setPreferableTarget(device->target);
  backend_used_ = device->name;

  spec_ = ResizeSpec{};
  spec_.width = int(p.get<std::int64_t>("input_width"));
  spec_.height = int(p.get<std::int64_t>("input_height"));
  spec_.fit = p.get<std::string>("fit") == "letterbox" ? Fit::kLetterbox : Fit::kStretch;
  const auto& m = p.get<std::vector<double>>("mean");
  const auto& sd = p.get<std::vector<double>>("std");
  blob_ = BlobOptions{cv::Scalar(m.at(0), m.at(1), m.at(2)), cv::Scalar(sd.at(0), sd.at(1), sd.at(2)),
                      p.get<double>("scale"), p.get<bool>("swap_rb")};
  decode_ = DecodeOptions{};
  decode_.input_width = spec_.width;
  decode_.input_height = spec_.height;
  decode_.score_threshold = float(p.get<double>("score_threshold"));
  decode_.yolo_normalized = p.get<bool>("yolo_normalized");
  decode_.nanodet_reg_max = int(p.get<std::int64_t>("nanodet_reg_max"));
  decode_.nanodet_center_offset = p.get<double>("nanodet_center_offset");
  decode_.class_ids.clear();
  for (std::int64_t c : p.get<std::vector<std::int64_t>>("person_class_ids")) decode_.class_ids.push_back(int(c));
  nms_iou_ = p.get<double>("nms_iou");
  output_class_id_ = int(p.get<std::int64_t>("output_class_id"));
  auto dec = parse_decoder(p.get<std::string>("decoder"));
  if (!dec) return dec.status();

  // One dry run: checks that the net runs on this input size and that its outputs fit.
  out_names_ = net_.getUnconnectedOutLayersNames();
  auto outs = forward(cv::Mat(spec_.height, spec_.width, CV_8UC3, cv::Scalar(114, 114, 114)));
  if (!outs)
    return InvalidArgument("model '" + model_ + "' does not run on a " + std::to_string(spec_.width) + "x" +
                           std::to_string(spec_.height) + " input on " + backend_used_ +
                           " (check input_width / input_height against the model): " + outs.status().message());
  return choose_decoder(*dec, *outs).with_context("model '" + model_ + "'");
}

Status OpenCvDnn::choose_decoder(DnnDecoder wanted, const std::vector<cv::Mat>& outs) {
  // Several outputs: a NanoDet head (auto or asked for); one output: SSD / YOLO by shape.
  if (wanted == DnnDecoder::kNanoDet || (wanted == DnnDecoder::kAuto && outs.size() > 1)) {
    auto levels = match_nanodet_outputs(outs, decode_);
    if (!levels) return levels.status();
    decoder_ = DnnDecoder::kNanoDet;
    return OkStatus();
  }
  auto resolved = resolve_decoder(wanted, outs.front());
  if (!resolved) return resolved.status();
  decoder_ = *resolved;
  return OkStatus();
}

Result<std::vector<cv::Mat>> OpenCvDnn::forward(const cv::Mat& input) {
  std::vector<cv::Mat> outs;
  try {
    net_.setInput(make_blob(input, blob_));
    net_.forward(outs, out_names_);
  } catch (const cv::Exception& e) {
    return Internal("forward failed (OpenCV says: " + e.err + ")");
  }
  if (outs.empty()) return Internal("the net produced no output");
  return outs;
}

Result<std::vector<Box>> OpenCvDnn::decode_outputs(const std::vector<cv::Mat>& outs) const {
  if (decoder_ == DnnDecoder::kNanoDet) return decode_nanodet(outs, decode_);
  return decode(decoder_, outs.front(), decode_);
}

Result<std::vector<Box>> OpenCvDnn::detect(const cv::Mat& input) {
  // input is already input_width x input_height (the node resized the ROI).
  auto outs = forward(input);
  if (!outs) return outs.status().with_context("model '" + model_ + "'");
  auto boxes = decode_outputs(*outs);
  if (!boxes) return boxes.status().with_context("model '" + model_ + "'");
  std::vector<Box> kept = nms_iou_ < 1.0 ? nms(std::move(*boxes), nms_iou_, true) : std::move(*boxes);
  if (output_class_id_ >= 0)
    for (Box& b : kept) b.class_id = output_class_id_;
  return kept;
}

}  // namespace mcdt::vision
