#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/eval/track_events.hpp>
#include <mcdt/node.hpp>

namespace mcdt::nodes {

/// Says how well a simulated fleet tracked: per robot, the error of its fused track
/// against the simulator's truth (RMS in 2D and 3D, after the track is initialized), the
/// mean NEES (3 = consistent), and NND (share of detector runs that found a person); and
/// the track life (eval/track_events.hpp): time to the first confirmed track,
/// confirmations, deletions, time in search, false tracks (confirmed farther than
/// `false_track_distance_m` from the truth), re-acquisition after `reacquire_after_s`.
/// Printed at the end of the run; `scores()` for tests.
///
///   - name: score
///     plugin: track_score
///     inputs:
///       tracks: {from: "*/tracker.track", policy: queue, size: 256}
///       detections: {from: "*/detector.detections", policy: queue, size: 256}
///       truth: sim.truth
class TrackScoreNode : public Node {
 public:
  struct RobotScore {
    std::uint64_t samples = 0, attempts = 0, positives = 0;
    double sum_sq_2d = 0, sum_sq_3d = 0, sum_nees = 0;
    std::uint64_t nees_samples = 0;
    eval::TrackEventCounter events;
    double rms_2d() const;
    double rms_3d() const;
    double nees() const;
    double nnd() const;  ///< percent
  };

  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Track> kTracks{"tracks"};
  static constexpr Input<Detections> kDetections{"detections"};
  static constexpr Input<GroundTruth> kTruth{"truth"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  const std::map<std::uint32_t, RobotScore>& scores() const { return scores_; }

 private:
  RobotScore& robot(std::uint32_t id);

  double skip_s_ = 0;
  eval::TrackEventOptions event_options_;
  std::map<std::uint32_t, RobotScore> scores_;
  std::vector<std::pair<TimeNs, Eigen::Vector3d>> truth_;  // time-ordered
};

}  // namespace mcdt::nodes
