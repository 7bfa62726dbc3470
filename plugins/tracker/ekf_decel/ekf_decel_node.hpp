#pragma once
// ekf_decel: fuses world measurements of the person from every robot into one track
// (paper Alg. 1 steps 4-7) with the exponentially decelerating model.
//
// Ports
//   in  measurements (queue)  mcdt.WorldMeasurements/1   own and other robots' (fan-in)
//   out track                 mcdt.Track/1               after every processed message
//
// Behaviour
//   - Sequential EKF updates in capture-time order through
//     estimation::OutOfSequenceFilter: a late message is inserted and the later ones
//     re-filtered from the bounded cache (`cache_size`); older than the cache: dropped
//     and counted (while the track is young and every measurement since its start is
//     still held, the track is instead rebuilt from them, so the result does not depend
//     on the arrival order).
//   - Chi-square gate (`gate_probability`, 3 dof) on every measurement; among several
//     measurements of one message, the nearest neighbour (smallest NIS against the state
//     predicted to the message time; for a late message, the newest state) is fused,
//     the others are discarded and counted.
//   - Start: from the first measurement (the highest score of its message), velocity 0,
//     humbly: position covariance the smallest upper bound of diag(initial_variance) and
//     init_inflation * Q.
//   - Life (estimation/track_lifecycle.hpp; Track::status): only a measurement known to
//     `start_max_sd` starts a track (a box the ROI cut is not); a new track is tentative;
//     confirmed (Track::initialized) when `confirm_hits` (M) of its first
//     `confirm_frames` (N) frames hit -- gated and agreeing with its earlier detections
//     (`confirm_max_speed`), the start included -- and its centroid
//     height is consistent with feet on the ground (`ground_*`); else deleted after its
//     N frames (search). Frames are this robot's own detector runs and the teammates'
//     runs that hit. A confirmed track without a gated update for `lost_after_s` (T) is
//     lost: search again, the last estimate published (has_estimate) as where to look.
//   - Reset: after a gap > `reset_gap_s` between the newest state and a message, on a
//     backwards capture-time jump beyond the cache by more than `backward_jump_s`, and
//     after `reinit_after_rejections` consecutive gated-out measurements (re-start from
//     the newest).
//   - `update_space`: world (default) updates with each measurement's z and Q, the
//     paper's converted measurement; image updates with its box (WorldMeasurement::box,
//     box_to_world's attach_box) by an iterated EKF in pixels, where the detector noise
//     is Gaussian (estimation/box_update.hpp; docs/math.md "Image-space updates"): no
//     depth bias from the 1/height conversion (linearised at the reported pose: for the
//     tracker that measured better than at the robot's previous pose, unlike for spbc).
//     Measurements without a box, and boxes the
//     state does not project into, use z and Q (counted). The start and the
//     nearest-neighbour choice use z and Q in both.
//   - Invalid measurements (NaN/inf z, Q not positive definite) are counted and never
//     fused; a message with nothing valid is did_not_run with the reason.
//   - Output: the state predicted to max(newest fused time, message capture time);
//     stamp capture time = Track::time, robot id of the node.
//
//   - name: tracker
//     plugin: ekf_decel
//     params: {gate_probability: 0.99, cache_size: 30}
//     inputs:
//       measurements:
//         - {from: project.measurements, policy: queue, size: 64}
//         - {from: transport.measurements, policy: queue, size: 64}

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <mcdt/descriptor.hpp>
#include <mcdt/estimation/decelerating_model.hpp>
#include <mcdt/estimation/oos_filter.hpp>
#include <mcdt/estimation/track_lifecycle.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/node.hpp>

namespace mcdt::nodes {

class EkfDecelNode : public Node {
 public:
  struct Stats {
    std::uint64_t messages = 0;        ///< measurement messages processed
    std::uint64_t measurements = 0;    ///< measurements seen
    std::uint64_t invalid = 0;         ///< NaN/inf z or Q not positive definite: never fused
    std::uint64_t nn_discarded = 0;    ///< not the nearest neighbour of their message
    std::uint64_t fused = 0;           ///< inserted into the filter (gated or not)
    std::uint64_t gated_out = 0;       ///< rejected by the chi-square gate when inserted
    std::uint64_t dropped_too_old = 0; ///< older than the cache
    std::uint64_t reordered = 0;       ///< late, inserted and re-filtered
    std::uint64_t rebuilt = 0;         ///< young track rebuilt for a measurement older than its start
    std::uint64_t starts = 0;          ///< tracks started (first, and after each reset)
    std::uint64_t resets_gap = 0, resets_backward = 0, resets_rejections = 0;
    std::uint64_t without_box = 0;     ///< update_space image: measurements that had no box (z, Q used)
    std::uint64_t confirmations = 0;   ///< tentative -> confirmed
    std::uint64_t tentative_deleted = 0;  ///< tentative tracks that did not confirm in N frames
    std::uint64_t not_grounded = 0;    ///< M of N reached but the height was off the ground
    std::uint64_t disagreeing = 0;     ///< gated, but not agreeing with the tentative track's detections
    std::uint64_t lost = 0;            ///< confirmed tracks lost after T without an update
    std::uint64_t not_started = 0;     ///< measurements too vague to start a track (start_max_sd)
    std::string last_reason;           ///< the latest rejection / reset, in words
  };

  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<WorldMeasurements> kMeasurements{"measurements"};
  static constexpr Output<Track> kTrack{"track"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  const Stats& stats() const { return stats_; }
  bool has_track() const { return filter_.has_value(); }
  bool confirmed() const { return lifecycle_ && lifecycle_->status() == TrackStatus::kConfirmed; }
  /// Gated updates fused since the track started (the initialiser not included).
  std::size_t accepted_updates() const;
  /// update_space image: image-space updates, and boxes that fell back to z and Q because
  /// the state did not project into their camera (re-filtered ones counted again).
  std::size_t box_updates() const;
  std::size_t box_fallbacks() const;

 private:
  double to_s(TimeNs t) const { return seconds(t - epoch_); }
  TimeNs to_ns(double t) const { return epoch_ + from_seconds(t); }
  /// A new track (new_track) or a young one rebuilt from its history.
  void start(const estimation::PositionMeasurement& m, bool new_track = true);
  /// Inserts into the filter with the bookkeeping; true when the gate accepted it.
  bool insert(const estimation::PositionMeasurement& m);
  /// What a message did to the track.
  enum class Hit { kNone, kGated, kStarted };
  Hit fuse(const std::vector<estimation::PositionMeasurement>& cands, const std::vector<float>& scores,
           const WorldMeasurements& wm, double t);
  /// Confirms, deletes a failed tentative track, or loses a stale confirmed one.
  void advance_lifecycle(double t);
  /// Confirmed and no gated update for T: lost, its last estimate kept as the seed.
  void drop_if_lost(double t);
  void publish(ProcessContext& ctx, double t, TimeNs capture);
  void rebuild(const estimation::PositionMeasurement& m);
  /// Drops the filter, keeping its box-update counts.
  void retire_filter();

  std::string name_;
  std::uint32_t robot_id_ = 0;
  estimation::ExponentialDecelerationModel model_;
  estimation::OosFilterOptions filter_options_;
  double init_inflation_ = 4.0;
  std::optional<estimation::TrackLifecycle> lifecycle_;
  estimation::GroundConsistency ground_;
  estimation::DetectionAgreement agreement_;
  estimation::TrackInitiator initiator_;
  struct Seed {
    estimation::PersonState state;
    double last_update = 0;
    std::uint64_t track_id = 0;
  };
  std::optional<Seed> seed_;  ///< the last estimate of a lost track, until a new one confirms
  bool depth_rescale_ = false;
  std::size_t box_updates_past_ = 0, box_fallbacks_past_ = 0;
  double reset_gap_ = 10.0, backward_jump_ = 1.0;
  std::size_t reinit_after_ = 5;

  bool epoch_set_ = false;
  TimeNs epoch_ = 0;
  std::optional<estimation::OutOfSequenceFilter> filter_;
  std::deque<double> cached_times_;  ///< mirror of the filter cache's times, sorted
  double base_time_ = 0;             ///< older than this: outside the cache
  std::vector<estimation::PositionMeasurement> history_;  ///< all since start, while complete
  bool history_complete_ = false;
  std::size_t inserted_ = 0;
  double last_accepted_ = 0;
  std::size_t reject_streak_ = 0;
  std::uint64_t out_seq_ = 0;
  Stats stats_;
};

}  // namespace mcdt::nodes
