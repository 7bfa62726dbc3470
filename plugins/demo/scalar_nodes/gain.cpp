#include "scalar_nodes.hpp"

#include <cmath>

#include <mcdt/messages/scalar.hpp>

namespace mcdt::demo {

NodeDescriptor Gain::describe() {
  return NodeDescriptor("gain", NodeKind::kFilter, "Scales a scalar: out = gain * in + offset.")
      .input(kIn, "value to scale")
      .output(kOut, "scaled value, same stamp as the input")
      .param(ParamSpec::Double("gain").def(1.0).range(-1e9, 1e9).doc("multiplier (unitless)"))
      .param(ParamSpec::Double("offset").def(0.0).range(-1e12, 1e12).doc("added after scaling"));
}

Status Gain::open(const Params& params, const NodeContext&) {
  gain_ = params.get<double>("gain");
  offset_ = params.get<double>("offset");
  return OkStatus();
}

Status Gain::process(ProcessContext& ctx) {
  const Scalar* in = ctx.get(kIn);
  if (!in) return ctx.did_not_run("no input");
  if (!std::isfinite(in->value))
    return InvalidArgument("input value is not finite (" + std::to_string(in->value) + ")");
  ctx.emit(kOut, Scalar{gain_ * in->value + offset_});
  return OkStatus();
}

}  // namespace mcdt::demo
