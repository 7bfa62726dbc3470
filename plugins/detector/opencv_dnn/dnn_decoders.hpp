#pragma once
/// \file
/// Output decoders of the opencv_dnn detector: SSD ([1,1,N,7]) and YOLO (v5 [1,N,5+C],
/// v8 [1,4+C,N]); NanoDet / GFL heads (several outputs) in nanodet_decoder.hpp. Boxes come
/// out in detector-input pixels.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <mcdt/messages/detections.hpp>
#include <mcdt/status.hpp>

namespace mcdt::vision {

enum class DnnDecoder { kAuto, kSsd, kYoloV5, kYoloV8, kNanoDet };
const char* to_string(DnnDecoder d);
Result<DnnDecoder> parse_decoder(const std::string& s);

struct DecodeOptions {
  int input_width = 300, input_height = 300;
  float score_threshold = 0.3f;
  std::vector<int> class_ids;       ///< keep only these classes (empty: all)
  bool yolo_normalized = false;     ///< YOLO boxes in [0,1] instead of input pixels
  /// SSD: subtracted from the label before the class filter (0 for Caffe SSD, whose
  /// label 0 is the background: the paper's SSD300 VOC0712 has person = 15).
  int label_offset = 0;
  int nanodet_reg_max = 10;            ///< NanoDet: bins per box side - 1 (NanoDet-m 416: 10)
  double nanodet_center_offset = 0.5;  ///< NanoDet: cell centre at (index + offset) * stride
};

/// "[1, 1, 100, 7]".
std::string shape_string(const cv::Mat& m);

/// The decoder that fits an output blob's shape, or an error naming what was expected.
/// kAuto: 4-D with last dimension 7 -> SSD; 3-D [1, A, B] -> v8 when B > A (anchors last)
/// and A >= 5, else v5 (needs B >= 6).
Result<DnnDecoder> resolve_decoder(DnnDecoder wanted, const cv::Mat& output);

/// Decodes one output blob (no NMS; the caller runs it). kNanoDet: use decode_nanodet().
Result<std::vector<Box>> decode(DnnDecoder decoder, const cv::Mat& output, const DecodeOptions& options);

}  // namespace mcdt::vision
