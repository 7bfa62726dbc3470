#include "dnn_decoders.hpp"

#include <algorithm>
#include <cmath>

namespace mcdt::vision {

const char* to_string(DnnDecoder d) {
  switch (d) {
    case DnnDecoder::kAuto: return "auto";
    case DnnDecoder::kSsd: return "ssd";
    case DnnDecoder::kYoloV5: return "yolov5";
    case DnnDecoder::kYoloV8: return "yolov8";
    case DnnDecoder::kNanoDet: return "nanodet";
  }
  return "?";
}

Result<DnnDecoder> parse_decoder(const std::string& s) {
  for (auto d : {DnnDecoder::kAuto, DnnDecoder::kSsd, DnnDecoder::kYoloV5, DnnDecoder::kYoloV8, DnnDecoder::kNanoDet})
    if (s == to_string(d)) return d;
  return InvalidArgument("unknown decoder '" + s + "': expected auto, ssd, yolov5, yolov8 or nanodet");
}

std::string shape_string(const cv::Mat& m) {
  std::string s = "[";
  for (int i = 0; i < m.dims; ++i) s += (i ? ", " : "") + std::to_string(m.size[i]);
  return s + "]";
}

namespace {
bool is_ssd_shape(const cv::Mat& m) { return m.dims == 4 && m.size[0] == 1 && m.size[1] == 1 && m.size[3] == 7; }
bool is_3d(const cv::Mat& m) { return m.dims == 3 && m.size[0] == 1; }
const char* expected(DnnDecoder d) {
  switch (d) {
    case DnnDecoder::kSsd: return "[1, 1, N, 7] (SSD DetectionOutput: image, label, score, x1, y1, x2, y2)";
    case DnnDecoder::kYoloV5: return "[1, N, 5 + C] (YOLOv5: cx, cy, w, h, objectness, C class scores)";
    case DnnDecoder::kYoloV8: return "[1, 4 + C, N] (YOLOv8: cx, cy, w, h, C class scores)";
    case DnnDecoder::kNanoDet: return "per stride [1, N, C] scores and [1, N, 4 (reg_max + 1)] box distributions (NanoDet)";
    default: return "[1, 1, N, 7] (SSD), [1, N, 5 + C] (YOLOv5) or [1, 4 + C, N] (YOLOv8)";
  }
}
bool keep_class(const DecodeOptions& o, int c) {
  return o.class_ids.empty() || std::find(o.class_ids.begin(), o.class_ids.end(), c) != o.class_ids.end();
}
}  // namespace

Result<DnnDecoder> resolve_decoder(DnnDecoder wanted, const cv::Mat& out) {
  if (out.depth() != CV_32F)
    return InvalidArgument("output blob is not float32 (shape " + shape_string(out) + ")");
  DnnDecoder d = wanted;
  if (d == DnnDecoder::kAuto) {
    if (is_ssd_shape(out))
      d = DnnDecoder::kSsd;
    else if (is_3d(out) && (out.size[1] >= 5 || out.size[2] >= 6)) {
      // Both layouts possible: anchors outnumber attributes in real models (8400 vs 84).
      const bool v8_fits = out.size[1] >= 5, v5_fits = out.size[2] >= 6;
      d = (v8_fits && (!v5_fits || out.size[2] > out.size[1])) ? DnnDecoder::kYoloV8 : DnnDecoder::kYoloV5;
    } else
      return InvalidArgument("output shape " + shape_string(out) + " fits no decoder; expected " + expected(d));
  }
  bool ok = false;
  switch (d) {
    case DnnDecoder::kSsd: ok = is_ssd_shape(out); break;
    case DnnDecoder::kYoloV5: ok = is_3d(out) && out.size[2] >= 6; break;
    case DnnDecoder::kYoloV8: ok = is_3d(out) && out.size[1] >= 5; break;
    default: break;
  }
  if (!ok)
    return InvalidArgument("output shape " + shape_string(out) + " does not fit decoder '" + to_string(d) +
                           "': expected " + expected(d));
  return d;
}

Result<std::vector<Box>> decode(DnnDecoder decoder, const cv::Mat& out, const DecodeOptions& o) {
  auto d = resolve_decoder(decoder, out);
  if (!d) return d.status();
  std::vector<Box> boxes;
  const float* p = out.ptr<float>();
  const double W = o.input_width, H = o.input_height;
  if (*d == DnnDecoder::kSsd) {
    const int n = out.size[2];
    for (int i = 0; i < n; ++i, p += 7) {
      const int label = int(std::lround(p[1])) - o.label_offset;
      const float score = p[2];
      if (!(score >= o.score_threshold) || !keep_class(o, label)) continue;
      Box b;
      b.left = std::clamp(double(p[3]), 0.0, 1.0) * W;
      b.top = std::clamp(double(p[4]), 0.0, 1.0) * H;
      b.right = std::clamp(double(p[5]), 0.0, 1.0) * W;
      b.bottom = std::clamp(double(p[6]), 0.0, 1.0) * H;
      b.score = score;
      b.class_id = label;
      if (b.width() > 0 && b.height() > 0) boxes.push_back(b);
    }
    return boxes;
  }
  // YOLO: element (anchor a, attribute k) at p[a * sa + k * sk].
  const bool v8 = *d == DnnDecoder::kYoloV8;
  const int anchors = v8 ? out.size[2] : out.size[1];
  const int attrs = v8 ? out.size[1] : out.size[2];
  const std::size_t sa = v8 ? 1 : attrs, sk = v8 ? anchors : 1;
  const int first_class = v8 ? 4 : 5;
  const int classes = attrs - first_class;
  const double sx = o.yolo_normalized ? W : 1.0, sy = o.yolo_normalized ? H : 1.0;
  for (int a = 0; a < anchors; ++a) {
    const float* e = p + a * sa;
    const float obj = v8 ? 1.f : e[4 * sk];
    if (!(obj >= o.score_threshold)) continue;
    int best = -1;
    float best_score = -1.f;
    for (int c = 0; c < classes; ++c) {
      if (!keep_class(o, c)) continue;
      const float s = e[(first_class + c) * sk];
      if (s > best_score) best_score = s, best = c;
    }
    if (best < 0) continue;
    const float score = obj * best_score;
    if (!(score >= o.score_threshold)) continue;
    const double cx = e[0] * sx, cy = e[1 * sk] * sy, w = e[2 * sk] * sx, h = e[3 * sk] * sy;
    Box b;
    b.left = std::clamp(cx - w / 2, 0.0, W);
    b.right = std::clamp(cx + w / 2, 0.0, W);
    b.top = std::clamp(cy - h / 2, 0.0, H);
    b.bottom = std::clamp(cy + h / 2, 0.0, H);
    b.score = score;
    b.class_id = best;
    if (b.width() > 0 && b.height() > 0) boxes.push_back(b);
  }
  return boxes;
}

}  // namespace mcdt::vision
