#pragma once
/// \file
/// Crop a region of interest out of a full image, resize it to a detector's input, and
/// map the detector's boxes back to full-image pixels.
///
/// Coordinates: full-image pixels with edges at integers, pixel (i, j) covering
/// [i, i+1) x [j, j+1) — the convention of mcdt::Box (right/bottom exclusive) and of
/// RegionOfInterest. A ROI with fractional edges is widened to whole pixels (floor of the
/// top-left, ceil of the bottom-right) and clipped to the image; only those pixels are
/// read (a cv::Mat view, no copy of the frame), so the cost follows the ROI and the
/// detector input, never the frame size.
///
/// Three ways to fit the ROI into the input (Fit):
///   - kStretch:   exactly width x height, aspect ratio not kept (SSD300 as trained and as
///                 the paper used it: a 4:3 ROI squeezed into 300x300);
///   - kLetterbox: aspect kept, scaled to fit inside width x height, the rest padded
///                 (YOLO-style), boxes on the padding are cut to the content;
///   - kHeight:    aspect kept, the ROI's height becomes `height`, the width follows
///                 (capped by max_width) — HOG, which scans any width.
///
/// Interpolation (measured in docs/results-vision.md):
///   - kLinear:    cv::INTER_LINEAR. Reads about 4 source pixels per output pixel: cost
///                 proportional to the OUTPUT, independent of the ROI's pixel count. Aliases
///                 when shrinking by large factors. The default (and what Caffe's SSD
///                 data layer does).
///   - kArea:      cv::INTER_AREA. Averages every source pixel: best anti-aliasing, cost
///                 proportional to the ROI's pixel count (grows with camera resolution).
///   - kPyrLinear: cv::pyrDown while the ROI is at least twice the target, then linear.
///                 Anti-aliased, cost ~ 1.3 x the ROI's pixel count but cheaper per pixel
///                 than kArea. Sub-pixel shift <= 0.5 input px (pyrDown's sampling phase).
///   - kNearest:   cv::INTER_NEAREST, cheapest, worst aliasing.
///
/// \code
///   mcdt::vision::ResizeSpec spec{300, 300, mcdt::vision::Fit::kStretch};
///   auto crop = mcdt::vision::crop_and_resize(frame.image, roi, spec);
///   if (!crop) return crop.status();
///   for (const mcdt::Box& b : detect(crop->input)) out.push_back(crop->to_image(b));
/// \endcode

#include <string>

#include <opencv2/core.hpp>

#include "mcdt/messages/detections.hpp"
#include "mcdt/messages/roi.hpp"
#include "mcdt/status.hpp"

namespace mcdt::vision {

enum class Interpolation { kLinear, kArea, kPyrLinear, kNearest };
/// "linear", "area", "pyr_linear", "nearest".
const char* to_string(Interpolation i);
Result<Interpolation> parse_interpolation(const std::string& name);

enum class Fit { kStretch, kLetterbox, kHeight };
/// "stretch", "letterbox", "height".
const char* to_string(Fit f);
Result<Fit> parse_fit(const std::string& name);

/// The detector input geometry.
struct ResizeSpec {
  int width = 300;   ///< kStretch / kLetterbox: input width; kHeight: ignored
  int height = 300;  ///< input height (all fits)
  Fit fit = Fit::kStretch;
  Interpolation interpolation = Interpolation::kLinear;
  cv::Scalar pad_value{114, 114, 114};  ///< kLetterbox padding (BGR)
  int max_width = 4096;                 ///< kHeight: cap on the input width
  /// Never enlarge: a ROI smaller than the input is kept at its native size (kHeight and
  /// kLetterbox only; kStretch always produces exactly width x height).
  bool no_upscale = false;
};

/// The whole pixels a ROI covers, clipped to the image. Empty (area 0) when the ROI does
/// not overlap the image or is empty/non-finite.
cv::Rect pixel_rect(const RegionOfInterest& roi, cv::Size image);

/// A cropped and resized ROI and the affine map back to the full image.
struct RoiCrop {
  /// The detector input. May be a view into the source image (when no resize is
  /// needed): treat it as read-only.
  cv::Mat input;
  cv::Rect source;                 ///< full-image pixels that were read
  double scale_x = 1, scale_y = 1; ///< input px per source px
  double pad_x = 0, pad_y = 0;     ///< letterbox offset of the content in input px
  cv::Rect content;                ///< the part of `input` holding image content

  /// Input pixel -> full-image pixel (edge convention, exact for all fits).
  double to_image_x(double x_in) const { return source.x + (x_in - pad_x) / scale_x; }
  double to_image_y(double y_in) const { return source.y + (y_in - pad_y) / scale_y; }

  /// A box in input pixels -> full-image pixels, cut to `source` (what the detector saw).
  /// Score and class are kept. The result may be empty (width or height <= 0) when the
  /// box lay entirely on the padding.
  Box to_image(const Box& input_box) const;
};

/// Crops `roi` out of `image` (any depth/channels) and resizes it per `spec`.
/// InvalidArgument when the image is empty, the spec's sizes are not positive, or the
/// ROI does not overlap the image.
Result<RoiCrop> crop_and_resize(const cv::Mat& image, const RegionOfInterest& roi, const ResizeSpec& spec);

/// The whole image as a ROI (origin kFullFrame).
inline RegionOfInterest whole_image_roi(cv::Size image) {
  return RegionOfInterest{0, 0, double(image.width), double(image.height), RegionOfInterest::Origin::kFullFrame};
}

}  // namespace mcdt::vision
