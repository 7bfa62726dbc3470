#include "scalar_nodes.hpp"

#include <mcdt/messages/scalar.hpp>

namespace mcdt::demo {

NodeDescriptor CounterSource::describe() {
  return NodeDescriptor("counter_source", NodeKind::kSource,
                        "Emits an arithmetic sequence on every clock tick (set tick_hz on the node).")
      .output(kOut, "the next value of the sequence")
      .param(ParamSpec::Double("start").def(0.0).range(-1e12, 1e12).doc("first value"))
      .param(ParamSpec::Double("step").def(1.0).range(-1e12, 1e12).doc("increment per tick"))
      .param(ParamSpec::Int("count").def(0).range(0.0, 1e12)
          .doc("number of values before end of stream (0: unbounded)"));
}

Status CounterSource::open(const Params& params, const NodeContext&) {
  next_ = params.get<double>("start");
  step_ = params.get<double>("step");
  remaining_ = params.get<std::int64_t>("count");
  unbounded_ = remaining_ == 0;
  return OkStatus();
}

Status CounterSource::process(ProcessContext& ctx) {
  if (!ctx.is_tick()) return ctx.did_not_run("counter_source only runs on its clock");
  if (!unbounded_ && remaining_-- <= 0) {
    ctx.end_of_stream();
    return ctx.did_not_run("sequence finished");
  }
  ctx.emit(kOut, Scalar{next_});
  next_ += step_;
  if (!unbounded_ && remaining_ == 0) ctx.end_of_stream();
  return OkStatus();
}

}  // namespace mcdt::demo
