#pragma once

#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

#include <mcdt/detector.hpp>

#include "dnn_decoders.hpp"
#include "dnn_runtime.hpp"

namespace mcdt::vision {

/// Any detector OpenCV's DNN module runs, on the ROI: Caffe SSD (the paper's SSD300
/// VOC0712, MobileNet-SSD), ONNX SSD-style [1,1,N,7] or YOLO (v5 [1,N,5+C], v8
/// [1,4+C,N]) outputs, or a NanoDet / GFL head (per stride scores + box distributions,
/// nanodet_decoder.hpp). The ROI is resized to input_width x input_height (stretched, as
/// SSD was trained, or letterboxed for YOLO), turned into a blob with
/// (pixel - mean) * scale / std (swap_rb for RGB models), run on the chosen backend /
/// target, decoded, filtered by class and score, and NMS'ed.
///
/// open() loads the model and runs one forward pass on a blank input, so a missing or
/// unreadable file, a backend / target this OpenCV cannot run, or an output of an
/// unexpected shape fails there, naming the file and what was expected.
///
///   - name: detector
///     plugin: opencv_dnn
///     service_time_ms: 257
///     params:
///       model: models/VGG_VOC0712_SSD_300x300_iter_120000.caffemodel
///       config: models/deploy.prototxt
///     inputs:
///       image: camera.image
///       roi: {from: roi.roi, feedback: true, max_staleness_ms: 2000}
class OpenCvDnn : public Detector {
 public:
  static constexpr const char* kTypeName = "opencv_dnn";
  static constexpr const char* kDoc =
      "Any OpenCV-DNN detector (Caffe SSD, MobileNet-SSD, ONNX SSD, YOLOv5/v8 or NanoDet) on the ROI.";
  static std::vector<ParamSpec> params();

  Status open(const Params& params, const NodeContext& context) override;
  ResizeSpec input_spec() const override { return spec_; }
  Result<std::vector<Box>> detect(const cv::Mat& input) override;

  /// The decoder chosen at open() (auto resolved).
  DnnDecoder decoder() const { return decoder_; }
  /// "opencv/cpu", "cuda/cuda_fp16", ... what the net runs on.
  const std::string& backend_used() const { return backend_used_; }

 private:
  cv::dnn::Net net_;
  ResizeSpec spec_;
  BlobOptions blob_;
  DnnDecoder decoder_ = DnnDecoder::kAuto;
  DecodeOptions decode_;
  double nms_iou_ = 0.45;
  int output_class_id_ = -1;
  std::string model_, backend_used_;
  std::vector<std::string> out_names_;

  Result<std::vector<cv::Mat>> forward(const cv::Mat& input);
  Result<std::vector<Box>> decode_outputs(const std::vector<cv::Mat>& outputs) const;
  Status choose_decoder(DnnDecoder wanted, const std::vector<cv::Mat>& outputs);
};

}  // namespace mcdt::vision
