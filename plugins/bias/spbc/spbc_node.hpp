#pragma once
// spbc: self-pose bias correction (paper Alg. 1 step 10, METHOD.md Step 10): estimates
// this robot's self-position offset from its own measurements against a track of the
// person, with estimation::PoseBiasFilter. Sign: true = reported - offset (BiasEstimate).
//
// Ports
//   in  measurements (trigger)            mcdt.WorldMeasurements/1  this robot's OWN (accept: own)
//   in  track        (latest, optional)   mcdt.Track/1  the fused track (own + others' measurements)
//   in  reference    (latest, optional)   mcdt.Track/1  a track built WITHOUT this robot's measurements
//   out bias                              mcdt.Bias/1   after every own message
//
// Which track to connect
//   reference (use this): a tracker fed only by the other robots' measurements (in
//     drone.yaml `ref_tracker`, fed by `rx.out`). It does not contain this robot's own
//     measurement, so the residual  applied + (z - p_ref)  sees the WHOLE remaining
//     offset and its noise  R_z + P_ref,pp  is that of two independent estimates. What
//     is observed is this robot's offset RELATIVE to the robots that built the reference;
//     it is absolute only when those are unbiased (e.g. an RTK-grade teammate running
//     no_bias). Robots that all estimate against each other observe only their relative
//     offsets; the common part is held only by the decay prior (README).
//   track (the reference implementation's choice, kept for compatibility): the fused
//     track already contains this robot's own measurements with weight w (its share of
//     the fused information), so the residual sees only (1 - w) of the remaining offset
//     - the estimate is biased toward zero - and  P_pp + R_z  ignores the correlation of
//     z and p through that share. Use only where no reference track can be built.
//
// `residual` selects: auto (default) - against `reference` from the first reference
// packet on, against `track` until then (or always, if `reference` is never connected);
// reference - only against `reference` (no update without one); track - only against
// `track` (a connected reference is ignored).
//
// `update_space: image` observes the offset in pixels instead: the own box (from
// box_to_world's attach_box) against the box the track predicts from the camera moved
// back by the offset not yet applied (PoseBiasFilter::update_box), free of the depth bias
// of the 3D residual. Its Jacobians are taken at this robot's previous pose (within 1 s),
// not this frame's, whose white noise would otherwise leak into the range (see
// geometry/box_observation.hpp).
//
// Per message: the offset is decayed to the message's capture time; then, only when the
// chosen track is initialized and valid, it is predicted to that time with the
// decelerating model (estimation::ExponentialDecelerationModel) and the own measurement
// nearest to it (smallest NIS) updates the offset with the pseudo-measurement
// o ~ applied + (z - p),  noise P_pp + R_z,  if it passes the chi-square gate.
// `applied` is the offset box_to_world already removed: with `measurements_corrected:
// true` (box_to_world's bias input wired to this node, the normal loop) it is the offset
// this node published last; false for raw measurements. Bad input (NaN, non-PSD) is
// counted and never used; another robot's message is refused (did_not_run) - wire
// `accept: own`.
//
//   - name: spbc
//     plugin: spbc
//     inputs:
//       measurements: {from: project.measurements, accept: own}
//       track: {from: tracker.track, feedback: true}
//       reference: ref_tracker.track     # tracker fed by the others' measurements only
//   (and on box_to_world:  bias: {from: spbc.bias, feedback: true, policy: latest})

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include <mcdt/descriptor.hpp>
#include <mcdt/estimation/chi_square.hpp>
#include <mcdt/estimation/decelerating_model.hpp>
#include <mcdt/estimation/pose_bias.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/node.hpp>

namespace mcdt::nodes {

class SpbcNode : public Node {
 public:
  struct Stats {
    std::uint64_t messages = 0;
    std::uint64_t updates = 0;          ///< offset updates (both kinds)
    std::uint64_t updates_reference = 0;  ///< of them against the reference track
    std::uint64_t updates_track = 0;      ///< of them against the fused track
    std::uint64_t gated_out = 0;        ///< nearest measurement outside the gate
    std::uint64_t no_track = 0;         ///< chosen track missing or not initialized: no update
    std::uint64_t invalid = 0;          ///< NaN / non-PSD measurement or track: never used
    std::uint64_t foreign = 0;          ///< messages of another robot: refused
    std::uint64_t box_updates = 0;      ///< updates in image space (update_space: image)
    std::uint64_t without_box = 0;      ///< update_space image, but the measurement had no box: world used
    /// Sums over the accepted updates: the diagonal of the world pseudo-measurement noise
    /// R_z + P_pp (m^2, also for image-space updates), the diagonal of its inverse (information, 1/m^2) and the NIS;
    /// divide by `updates` for the means.
    Eigen::Vector3d noise_variance_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d information_sum = Eigen::Vector3d::Zero();
    double nis_sum = 0;
    std::string last_reason;
  };
  enum class Residual { kAuto, kReference, kTrack };

  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<WorldMeasurements> kMeasurements{"measurements"};
  static constexpr Input<Track> kTrack{"track"};
  static constexpr Input<Track> kReference{"reference"};
  static constexpr Output<BiasEstimate> kBias{"bias"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  const Stats& stats() const { return stats_; }
  const estimation::PoseBiasFilter& filter() const { return filter_; }

 private:
  /// `track` predicted to `capture` with the decelerating model (a slightly newer track
  /// is stepped back linearly).
  Result<estimation::PersonState> track_at(const Track& track, TimeNs capture) const;

  bool use_box(const WorldMeasurement& w) const { return image_space_ && w.box.has_value(); }

  std::string name_;
  std::uint32_t robot_id_ = 0;
  estimation::PoseBiasFilter filter_;
  estimation::ExponentialDecelerationModel model_;
  estimation::ChiSquareGate gate_;
  Residual residual_ = Residual::kAuto;
  bool seen_reference_ = false;
  bool corrected_ = true;
  bool image_space_ = false;
  bool started_ = false;
  TimeNs epoch_ = 0;
  Eigen::Vector3d published_ = Eigen::Vector3d::Zero();
  std::optional<geometry::Pose> previous_pose_;  ///< own corrected pose of the previous message
  TimeNs previous_pose_time_ = 0;
  Stats stats_;
};

}  // namespace mcdt::nodes
