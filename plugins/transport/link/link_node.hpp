#pragma once

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/node.hpp>

namespace mcdt::transport {

/// An in-process network link: forwards every packet after a latency with jitter, or loses
/// it. One instance per receiving robot gives independent links; a zero-latency instance
/// in the world is a bus that fans robots' measurements in and out.
///
/// Packets of any type travel (the port is typed per instantiation by the `type` param).
///
///   - name: rx
///     plugin: measurement_link
///     params: {latency_ms: 20, jitter_ms: 10, loss: 0.01}
///     inputs:
///       in: {from: world/bus.out, policy: queue, size: 64, accept: others}
template <class Message>
class LinkNode : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Message> kIn{"in"};
  static constexpr Output<Message> kOut{"out"};
  static NodeDescriptor describe_as(const char* type_name, const char* what);
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;

 private:
  double latency_ms_ = 0, jitter_ms_ = 0, loss_ = 0;
  std::uint32_t stop_robot_ = 0;
  TimeNs stop_after_ = -1;
};

/// Links for the two message types robots share (Algorithm 1, steps 2-3).
class MeasurementLink : public LinkNode<WorldMeasurements> {
 public:
  static NodeDescriptor describe();
};
class PoseLink : public LinkNode<PoseWithCovariance> {
 public:
  static NodeDescriptor describe();
};

}  // namespace mcdt::transport
