#include "no_bias_node.hpp"

#include <mcdt/messages/command.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/messages/world_measurement.hpp>

namespace mcdt::nodes {

NodeDescriptor NoBiasNode::describe() {
  return NodeDescriptor("no_bias", NodeKind::kBias,
                        "Always a zero self-position offset with zero covariance (No-SPBC ablation).")
      .input(kMeasurements, "this robot's own measurements (trigger); paces the output")
      .optional_input(kTrack, "unused (same ports as spbc)")
      .optional_input(kReference, "unused (same ports as spbc)")
      .output(kBias, "offset 0 m, covariance 0");
}

Status NoBiasNode::process(ProcessContext& ctx) {
  if (!ctx.get(kMeasurements)) return ctx.did_not_run("no_bias: no measurements packet");
  BiasEstimate b;
  b.offset.setZero();
  b.covariance.setZero();
  ctx.emit(kBias, b);
  return OkStatus();
}

}  // namespace mcdt::nodes
