#include "mcdt/vision/roi_crop.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace mcdt::vision {

const char* to_string(Interpolation i) {
  switch (i) {
    case Interpolation::kLinear: return "linear";
    case Interpolation::kArea: return "area";
    case Interpolation::kPyrLinear: return "pyr_linear";
    case Interpolation::kNearest: return "nearest";
  }
  return "?";
}

Result<Interpolation> parse_interpolation(const std::string& name) {
  for (auto i : {Interpolation::kLinear, Interpolation::kArea, Interpolation::kPyrLinear, Interpolation::kNearest})
    if (name == to_string(i)) return i;
  return InvalidArgument("unknown interpolation '" + name + "': expected linear, area, pyr_linear or nearest");
}

const char* to_string(Fit f) {
  switch (f) {
    case Fit::kStretch: return "stretch";
    case Fit::kLetterbox: return "letterbox";
    case Fit::kHeight: return "height";
  }
  return "?";
}

Result<Fit> parse_fit(const std::string& name) {
  for (auto f : {Fit::kStretch, Fit::kLetterbox, Fit::kHeight})
    if (name == to_string(f)) return f;
  return InvalidArgument("unknown fit '" + name + "': expected stretch, letterbox or height");
}

cv::Rect pixel_rect(const RegionOfInterest& roi, cv::Size image) {
  if (!std::isfinite(roi.x) || !std::isfinite(roi.y) || !std::isfinite(roi.width) || !std::isfinite(roi.height) ||
      roi.empty())
    return {};
  const double l = std::max(0.0, std::floor(roi.x));
  const double t = std::max(0.0, std::floor(roi.y));
  const double r = std::min<double>(image.width, std::ceil(roi.x + roi.width));
  const double b = std::min<double>(image.height, std::ceil(roi.y + roi.height));
  if (!(r > l && b > t)) return {};
  return cv::Rect(int(l), int(t), int(r - l), int(b - t));
}

Box RoiCrop::to_image(const Box& in) const {
  Box out = in;
  out.left = std::clamp(to_image_x(in.left), double(source.x), double(source.x + source.width));
  out.right = std::clamp(to_image_x(in.right), double(source.x), double(source.x + source.width));
  out.top = std::clamp(to_image_y(in.top), double(source.y), double(source.y + source.height));
  out.bottom = std::clamp(to_image_y(in.bottom), double(source.y), double(source.y + source.height));
  return out;
}

namespace {

void resize_into(const cv::Mat& src, cv::Mat& dst, cv::Size size, Interpolation interp) {
  if (src.size() == size) {
    dst = src;  // a view: nothing to do
    return;
  }
  switch (interp) {
    case Interpolation::kLinear: cv::resize(src, dst, size, 0, 0, cv::INTER_LINEAR); return;
    case Interpolation::kNearest: cv::resize(src, dst, size, 0, 0, cv::INTER_NEAREST); return;
    case Interpolation::kArea: cv::resize(src, dst, size, 0, 0, cv::INTER_AREA); return;
    case Interpolation::kPyrLinear: {
      cv::Mat cur = src;
      while (cur.cols >= 2 * size.width && cur.rows >= 2 * size.height) {
        cv::Mat next;
        cv::pyrDown(cur, next);
        cur = next;
      }
      if (cur.size() == size)
        dst = cur;
      else
        cv::resize(cur, dst, size, 0, 0, cv::INTER_LINEAR);
      return;
    }
  }
}

}  // namespace

Result<RoiCrop> crop_and_resize(const cv::Mat& image, const RegionOfInterest& roi, const ResizeSpec& spec) {
  if (image.empty()) return InvalidArgument("crop_and_resize: empty image");
  if (spec.height <= 0 || (spec.fit != Fit::kHeight && spec.width <= 0) || spec.max_width <= 0)
    return InvalidArgument("crop_and_resize: input size must be positive, got " + std::to_string(spec.width) + "x" +
                           std::to_string(spec.height));
  RoiCrop c;
  c.source = pixel_rect(roi, image.size());
  if (c.source.area() <= 0)
    return InvalidArgument("ROI [" + std::to_string(roi.x) + ", " + std::to_string(roi.y) + ", " +
                           std::to_string(roi.width) + " x " + std::to_string(roi.height) +
                           "] does not overlap the " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                           " image");
  const cv::Mat view = image(c.source);
  const double sw = c.source.width, sh = c.source.height;

  switch (spec.fit) {
    case Fit::kStretch: {
      const cv::Size size(spec.width, spec.height);
      resize_into(view, c.input, size, spec.interpolation);
      c.scale_x = size.width / sw;
      c.scale_y = size.height / sh;
      c.content = cv::Rect(0, 0, size.width, size.height);
      break;
    }
    case Fit::kHeight: {
      double s = spec.height / sh;
      if (spec.no_upscale) s = std::min(s, 1.0);
      if (sw * s > spec.max_width) s = spec.max_width / sw;
      const cv::Size size(std::max(1, int(std::lround(sw * s))), std::max(1, int(std::lround(sh * s))));
      resize_into(view, c.input, size, spec.interpolation);
      c.scale_x = size.width / sw;
      c.scale_y = size.height / sh;
      c.content = cv::Rect(0, 0, size.width, size.height);
      break;
    }
    case Fit::kLetterbox: {
      double s = std::min(spec.width / sw, spec.height / sh);
      if (spec.no_upscale) s = std::min(s, 1.0);
      const cv::Size inner(std::clamp(int(std::lround(sw * s)), 1, spec.width),
                           std::clamp(int(std::lround(sh * s)), 1, spec.height));
      cv::Mat resized;
      resize_into(view, resized, inner, spec.interpolation);
      const int px = (spec.width - inner.width) / 2, py = (spec.height - inner.height) / 2;
      if (px == 0 && py == 0 && inner.width == spec.width && inner.height == spec.height) {
        c.input = resized;
      } else {
        c.input.create(spec.height, spec.width, image.type());
        c.input.setTo(spec.pad_value);
        resized.copyTo(c.input(cv::Rect(px, py, inner.width, inner.height)));
      }
      c.scale_x = inner.width / sw;
      c.scale_y = inner.height / sh;
      c.pad_x = px;
      c.pad_y = py;
      c.content = cv::Rect(px, py, inner.width, inner.height);
      break;
    }
  }
  return c;
}

}  // namespace mcdt::vision
