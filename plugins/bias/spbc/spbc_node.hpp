#pragma once
// spbc: self-pose bias correction (paper Alg. 1 step 10, METHOD.md Step 10): estimates
// this robot's self-position offset from its own measurements and the fused track, with
// estimation::PoseBiasFilter. Sign: true = reported - offset (BiasEstimate).
//
// Ports
//   in  measurements (trigger) mcdt.WorldMeasurements/1  this robot's OWN (accept: own)
//   in  track        (latest)  mcdt.Track/1              the fused track
//   out bias                   mcdt.Bias/1               after every own message
//
// Per message: the offset is decayed to the message's capture time; then, only when the
// track is initialized and valid, the track is predicted to that time and the own
// measurement nearest to it (smallest NIS) updates the offset with the
// pseudo-measurement  o ~ applied + (z - p),  noise P_pp + R_z, if it passes the
// chi-square gate. `applied` is the offset box_to_world already removed: with
// `measurements_corrected: true` (box_to_world's bias input wired to this node, the
// normal loop) it is the offset this node published last; false for raw measurements.
// Bad input (NaN, non-PSD) is counted and never used; another robot's message is
// refused (did_not_run) - wire `accept: own`.
//
//   - name: spbc
//     plugin: spbc
//     inputs:
//       measurements: {from: project.measurements, accept: own}
//       track: tracker.track
//   (and on box_to_world:  bias: {from: spbc.bias, feedback: true, policy: latest})

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include <mcdt/descriptor.hpp>
#include <mcdt/estimation/chi_square.hpp>
#include <mcdt/estimation/decelerating_model.hpp>
#include <mcdt/estimation/pose_bias.hpp>
#include <mcdt/node.hpp>

namespace mcdt::nodes {

class SpbcNode : public Node {
 public:
  struct Stats {
    std::uint64_t messages = 0;
    std::uint64_t updates = 0;          ///< offset updates
    std::uint64_t gated_out = 0;        ///< nearest measurement outside the gate
    std::uint64_t no_track = 0;         ///< track missing or not initialized: no update
    std::uint64_t invalid = 0;          ///< NaN / non-PSD measurement or track: never used
    std::uint64_t foreign = 0;          ///< messages of another robot: refused
    std::string last_reason;
  };

  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

  const Stats& stats() const { return stats_; }
  const estimation::PoseBiasFilter& filter() const { return filter_; }

 private:
  std::string name_;
  std::uint32_t robot_id_ = 0;
  estimation::PoseBiasFilter filter_;
  estimation::ExponentialDecelerationModel model_;
  estimation::ChiSquareGate gate_;
  bool corrected_ = true;
  bool started_ = false;
  TimeNs epoch_ = 0;
  Eigen::Vector3d published_ = Eigen::Vector3d::Zero();
  Stats stats_;
};

}  // namespace mcdt::nodes
