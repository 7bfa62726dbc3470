#pragma once
/// \file
/// Draws what one robot's pipeline made of one frame: the ROI the detector looked at,
/// every box with its score, the track's projected centroid with its k-sigma ellipse
/// (pixels, from back_project), and a status line.

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

#include <mcdt/estimation/ellipse.hpp>
#include <mcdt/messages/detections.hpp>

namespace mcdt::nodes {

/// The tracker's state as a Track message shows it.
enum class TrackState {
  kNone,       ///< no Track received yet for this robot
  kSearch,     ///< no filter: the detector searches (Track without a state)
  kTentative,  ///< a filter started, not yet confirmed (initialized = false)
  kConfirmed,  ///< initialized = true
};
const char* to_string(TrackState s);

struct FrameAnnotation {
  double time_s = 0;
  std::uint32_t robot_id = 0;
  std::optional<Detections> detections;  ///< nullopt: the detector skipped this frame
  TrackState track_state = TrackState::kNone;
  std::optional<estimation::Ellipse2> track_ellipse;  ///< full-image pixels
  std::string track_note;                             ///< why there is no ellipse, if none
};

/// A BGR8 copy of `bgr` resized by `scale` with the annotation drawn on it.
cv::Mat annotate_frame(const cv::Mat& bgr, const FrameAnnotation& a, double scale);

/// The status line, e.g. "t 12.30 s | robot 1 | detector ran: 1 box | track confirmed".
std::string status_line(const FrameAnnotation& a);

}  // namespace mcdt::nodes
