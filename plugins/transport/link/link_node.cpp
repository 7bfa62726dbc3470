#include "link_node.hpp"

#include <random>


namespace mcdt::transport {

template <class Message>
NodeDescriptor LinkNode<Message>::describe_as(const char* type_name, const char* what) {
  return NodeDescriptor(type_name, NodeKind::kTransport,
                        std::string("In-process link for ") + what +
                            ": forwards each packet after latency + |N(0, jitter)|, or loses it.")
      .input(kIn, "packets to send")
      .output(kOut, "packets received, same stamp")
      .param(ParamSpec::Double("latency_ms").def(0.0).range(0.0, 60000.0).doc("fixed delay, ms"))
      .param(ParamSpec::Double("jitter_ms").def(0.0).range(0.0, 60000.0)
          .doc("stddev of an extra half-normal delay, ms (reorders packets)"))
      .param(ParamSpec::Double("loss").def(0.0).range(0.0, 1.0).doc("probability that a packet is lost"))
      .param(ParamSpec::Int("drop_from_robot").def(0).range(0.0, 1e6)
          .doc("fault injection: stop forwarding this robot's packets (0: none) ..."))
      .param(ParamSpec::Double("drop_after_s").def(-1.0).range(-1.0, 1e9)
          .doc("... from this capture time on, s (negative: never)"));
}

template <class Message>
Status LinkNode<Message>::open(const Params& p, const NodeContext&) {
  latency_ms_ = p.get<double>("latency_ms");
  jitter_ms_ = p.get<double>("jitter_ms");
  loss_ = p.get<double>("loss");
  stop_robot_ = static_cast<std::uint32_t>(p.get<std::int64_t>("drop_from_robot"));
  const double after = p.get<double>("drop_after_s");
  stop_after_ = after < 0 ? -1 : from_seconds(after);
  return OkStatus();
}

template <class Message>
Status LinkNode<Message>::process(ProcessContext& ctx) {
  Packet in = ctx.input(kIn);
  if (!in) return ctx.did_not_run("no packet");
  auto& rng = ctx.rng();
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double u = uni(rng), g = gauss(rng);  // always drawn: loss does not shift later draws
  if (stop_robot_ != 0 && in.stamp().robot_id == stop_robot_ && stop_after_ >= 0 &&
      in.stamp().capture_time >= stop_after_)
    return ctx.did_not_run("robot silenced by fault injection");
  if (u < loss_) return ctx.did_not_run("lost");
  const double delay_ms = latency_ms_ + std::abs(g) * jitter_ms_;
  if (delay_ms <= 0)
    ctx.emit_packet(kOut, in);
  else
    ctx.emit_packet_after(kOut, in, from_millis(delay_ms));
  return OkStatus();
}

template class LinkNode<WorldMeasurements>;
template class LinkNode<PoseWithCovariance>;

NodeDescriptor MeasurementLink::describe() {
  return describe_as("measurement_link", "world measurements (mcdt.WorldMeasurements)");
}
NodeDescriptor PoseLink::describe() { return describe_as("pose_link", "self-poses (mcdt.Pose)"); }

}  // namespace mcdt::transport
