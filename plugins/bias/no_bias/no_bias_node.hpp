#pragma once
// no_bias: the No-SPBC ablation. Same ports as spbc; publishes a zero offset with zero
// covariance for every own measurement message, so box_to_world projects with the
// reported pose unchanged.
//
//   in  measurements (trigger) mcdt.WorldMeasurements/1   paces the output
//   in  track        (latest, optional)  mcdt.Track/1     unused
//   in  reference    (latest, optional)  mcdt.Track/1     unused
//   out bias                   mcdt.Bias/1                offset 0, covariance 0
//
//   - name: bias
//     plugin: no_bias
//     inputs:
//       measurements: {from: project.measurements, accept: own}
//       track: tracker.track

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/node.hpp>

namespace mcdt::nodes {

class NoBiasNode : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<WorldMeasurements> kMeasurements{"measurements"};
  static constexpr Input<Track> kTrack{"track"};
  static constexpr Input<Track> kReference{"reference"};
  static constexpr Output<BiasEstimate> kBias{"bias"};
  static NodeDescriptor describe();
  Status process(ProcessContext& ctx) override;
};

}  // namespace mcdt::nodes
