#include "no_bias_node.hpp"

#include <mcdt/messages/command.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/messages/world_measurement.hpp>

namespace mcdt::nodes {

NodeDescriptor NoBiasNode::describe() {
  return NodeDescriptor("no_bias", NodeKind::kBias,
                        "Always a zero self-position offset with zero covariance (No-SPBC ablation).")
      .input<WorldMeasurements>("measurements", "this robot's own measurements (trigger); paces the output")
      .optional_input<Track>("track", "unused (same ports as spbc)")
      .optional_input<Track>("reference", "unused (same ports as spbc)")
      .output<BiasEstimate>("bias", "offset 0 m, covariance 0");
}

Status NoBiasNode::process(ProcessContext& ctx) {
  if (!ctx.get<WorldMeasurements>("measurements")) return ctx.did_not_run("no_bias: no measurements packet");
  BiasEstimate b;
  b.offset.setZero();
  b.covariance.setZero();
  ctx.emit("bias", b);
  return OkStatus();
}

}  // namespace mcdt::nodes
