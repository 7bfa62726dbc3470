#include "frame_annotator.hpp"

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace mcdt::nodes {

namespace {

const cv::Scalar kRoiFromTrack{60, 200, 60};  // BGR: green, ROI chosen from the track
const cv::Scalar kRoiSearch{0, 160, 255};      // orange, whole-image / fallback search
const cv::Scalar kBox{40, 40, 230};            // red
const cv::Scalar kTrack{255, 220, 0};          // cyan

cv::Point2d scaled(double x, double y, double s) { return {x * s, y * s}; }

void draw_label(cv::Mat& img, const std::string& text, cv::Point org, double font_scale, const cv::Scalar& colour) {
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline);
  cv::rectangle(img, {org.x, org.y - sz.height - 4}, {org.x + sz.width + 4, org.y + baseline}, cv::Scalar(0, 0, 0),
                cv::FILLED);
  cv::putText(img, text, {org.x + 2, org.y - 2}, cv::FONT_HERSHEY_SIMPLEX, font_scale, colour, 1, cv::LINE_AA);
}

void draw_detections(cv::Mat& img, const Detections& d, double s, double font, int thick) {
  const cv::Scalar roi_colour = d.roi.origin == RegionOfInterest::Origin::kTrack ? kRoiFromTrack : kRoiSearch;
  cv::rectangle(img, cv::Rect2d(scaled(d.roi.x, d.roi.y, s), cv::Size2d(d.roi.width * s, d.roi.height * s)),
                roi_colour, thick + 1, cv::LINE_AA);
  for (const Box& b : d.boxes) {
    cv::rectangle(img, cv::Rect2d(scaled(b.left, b.top, s), cv::Size2d(b.width() * s, b.height() * s)), kBox, thick,
                  cv::LINE_AA);
    char score[16];
    std::snprintf(score, sizeof score, "%.2f", b.score);
    draw_label(img, score, scaled(b.left, b.top, s), font, kBox);
  }
}

void draw_track(cv::Mat& img, const estimation::Ellipse2& e, double s, int thick) {
  const cv::Point2d c = scaled(e.center.x(), e.center.y(), s);
  // cv::ellipse takes integer geometry: draw with 4 bits of sub-pixel precision.
  constexpr int kShift = 4;
  constexpr double kOne = 1 << kShift;
  const cv::Size axes(int(std::lround(e.semi_major * s * kOne)), int(std::lround(e.semi_minor * s * kOne)));
  const cv::Point centre(int(std::lround(c.x * kOne)), int(std::lround(c.y * kOne)));
  cv::ellipse(img, centre, axes, e.angle_rad * 180.0 / M_PI, 0, 360, kTrack, thick, cv::LINE_AA, kShift);
  const int arm = std::max(4, 3 * thick);
  cv::drawMarker(img, cv::Point(int(std::lround(c.x)), int(std::lround(c.y))), kTrack, cv::MARKER_CROSS, 2 * arm,
                 thick, cv::LINE_AA);
}

}  // namespace

const char* to_string(TrackState s) {
  switch (s) {
    case TrackState::kNone: return "none yet";
    case TrackState::kSearch: return "search";
    case TrackState::kTentative: return "tentative";
    case TrackState::kConfirmed: return "confirmed";
  }
  return "?";
}

std::string status_line(const FrameAnnotation& a) {
  char head[64];
  std::snprintf(head, sizeof head, "t %.2f s | robot %u | ", a.time_s, a.robot_id);
  std::string s = head;
  if (!a.detections) {
    s += "detector skipped";
  } else {
    const std::size_t n = a.detections->boxes.size();
    s += "detector ran (" +
         std::string(a.detections->roi.origin == RegionOfInterest::Origin::kTrack ? "active ROI" : "whole image") +
         "): " + std::to_string(n) + (n == 1 ? " box" : " boxes");
  }
  s += std::string(" | track ") + to_string(a.track_state);
  if (!a.track_note.empty()) s += " (" + a.track_note + ")";
  return s;
}

cv::Mat annotate_frame(const cv::Mat& bgr, const FrameAnnotation& a, double scale) {
  cv::Mat img;
  if (scale == 1.0) img = bgr.clone();
  else cv::resize(bgr, img, cv::Size(), scale, scale, cv::INTER_AREA);
  // Line widths and text grow with the output size so a 4K frame stays readable.
  const double font = std::max(0.45, img.rows / 900.0);
  const int thick = std::max(1, int(std::lround(img.rows / 400.0)));
  if (a.detections) draw_detections(img, *a.detections, scale, font, thick);
  if (a.track_ellipse) draw_track(img, *a.track_ellipse, scale, thick);
  draw_label(img, status_line(a), {4, int(std::lround(30 * font)) + 4}, font, cv::Scalar(255, 255, 255));
  return img;
}

}  // namespace mcdt::nodes
