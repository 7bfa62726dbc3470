#include "scalar_nodes.hpp"

#include <mcdt/messages/scalar.hpp>

namespace mcdt::demo {

NodeDescriptor ScalarPrinter::describe() {
  return NodeDescriptor("scalar_printer", NodeKind::kSink,
                        "Prints each value with its capture time; prints count and sum at close.")
      .input(kIn, "values to print")
      .param(ParamSpec::Bool("quiet").def(false).doc("only print the final count and sum"));
}

Status ScalarPrinter::open(const Params& params, const NodeContext& context) {
  name_ = context.node_name;
  quiet_ = params.get<bool>("quiet");
  return OkStatus();
}

Status ScalarPrinter::process(ProcessContext& ctx) {
  const Scalar* in = ctx.get(kIn);
  if (!in) return ctx.did_not_run("no input");
  ++count_;
  sum_ += in->value;
  if (!quiet_)
    std::printf("%s: t=%.3f s seq=%llu value=%g\n", name_.c_str(), seconds(ctx.stamp().capture_time),
                static_cast<unsigned long long>(ctx.stamp().sequence), in->value);
  return OkStatus();
}

void ScalarPrinter::close() {
  std::printf("%s: %llu values, sum %g\n", name_.c_str(), static_cast<unsigned long long>(count_), sum_);
}

}  // namespace mcdt::demo
