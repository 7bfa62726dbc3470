#pragma once
// active_roi: the next detection ROI from the fused track (paper Alg. 1 steps 8-9).
//
// Ports (the same on active_roi, full_frame and fixed_crop, so an ablation is one line)
//   in  track  (trigger)          mcdt.Track/1
//   in  pose   (latest)           mcdt.Pose/1        this robot's self-pose
//   in  camera (latest)           mcdt.CameraInfo/1  intrinsics, mount, image size
//   in  bias   (latest, optional) mcdt.Bias/1        self-position offset (pose - offset)
//   in  detections (latest, opt.) mcdt.Detections/1  this robot's detector output (search pacing)
//   out roi                       mcdt.Roi/1         full-image pixels; origin kTrack, kSearch
//                                                    or kFallback
//
// A tentative or confirmed track (Track::status) is followed: the track is predicted
// with the decelerating model (estimation::
// ExponentialDecelerationModel, the tracker's parameters) to max(track time, now +
// lead_time_ms) and handed to geometry::compute_active_roi (k sigma margins on head and
// feet, aspect, minimum height, kept inside the image). Falls back to the WHOLE image
// (origin kFallback) when the track is not initialized, not updated for
// lost_timeout_s, invalid (NaN, non-PSD), the pose is missing or invalid, or the
// prediction is behind the camera / off the image. With `search: footprint` it searches
// instead: one window of the camera's ground footprint per detector run, sized for the
// height prior (geometry/search_windows.hpp), nearest first -- or, when the track carries
// the last estimate of a lost track (has_estimate), nearest that estimate first
// (search_cycle.hpp). Without camera info there is no image size: did_not_run.
//
//   - name: roi
//     plugin: active_roi          # or full_frame / fixed_crop (ablations)
//     params: {lead_time_ms: 257, k_sigma: 3}
//     inputs:
//       track: {from: tracker.track, feedback: true, policy: latest}   # or trigger if acyclic
//       pose: localization.pose
//       camera: camera.info

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <mcdt/descriptor.hpp>
#include <mcdt/estimation/decelerating_model.hpp>
#include <mcdt/geometry/active_roi.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/node.hpp>

#include "search_cycle.hpp"

namespace mcdt::nodes {

class ActiveRoiNode : public Node {
 public:
  struct Stats {
    std::uint64_t runs = 0;
    std::uint64_t from_track = 0;
    std::uint64_t fallbacks = 0;
    std::uint64_t search_windows = 0;  ///< fallbacks answered with a footprint window
    std::map<std::string, std::uint64_t> fallback_reasons;
    std::string last_reason;
  };

  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Track> kTrack{"track"};
  static constexpr Input<PoseWithCovariance> kPose{"pose"};
  static constexpr Input<CameraInfo> kCamera{"camera"};
  static constexpr Input<BiasEstimate> kBias{"bias"};
  static constexpr Input<Detections> kDetections{"detections"};
  static constexpr Output<RegionOfInterest> kRoi{"roi"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  const Stats& stats() const { return stats_; }

 private:
  std::optional<RegionOfInterest> search_window(ProcessContext& ctx, const CameraInfo& cam,
                                                const PoseWithCovariance& pose, const Track& track);

  std::string name_;
  estimation::ExponentialDecelerationModel model_;
  geometry::ActiveRoiOptions options_;
  TimeNs lead_ = 0;
  double lost_timeout_ = 3.0;
  bool search_footprint_ = false;
  double search_seed_radius_ = 3.0, person_speed_ = 2.0;
  SearchCycle search_;
  Stats stats_;
};

}  // namespace mcdt::nodes
