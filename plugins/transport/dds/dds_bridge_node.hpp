#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/node.hpp>

#include "bridge_stats.hpp"
#include "dds_endpoint.hpp"
#include "wire_codec.hpp"

namespace mcdt::transport::dds {

/// A robot's end of a DDS topic its team shares. Packets on `in` (this robot's own) are
/// published; on every clock tick the samples teammates published are taken, checked
/// (wire_codec.hpp: a bad one is dropped and counted, never passed on), put through the
/// optional fault model (loss, latency, jitter) and emitted on `out` with their original
/// stamp (capture time converted back from the wire's system clock, same sequence and
/// robot id). Realtime mode only.
///
///   - name: dds_measurements
///     plugin: dds_world_measurements
///     tick_hz: 500                    # how often received samples are taken
///     params: {domain_id: 7, team: red, robot_ids: [1, 2, 3]}
///     inputs:
///       in: {from: world/bus.out, policy: queue, size: 64, accept: own}
template <class Message>
class DdsBridgeNode : public Node {
 public:
  static NodeDescriptor describe_as(const char* type_name, const char* what, const char* topic, int history_depth);
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;
  const BridgeStats& stats() const { return stats_; }
  /// Teammates' writers discovered on the topic.
  int matched_writers() const { return endpoint_ ? endpoint_->matched_writers() : 0; }

 private:
  Status publish(ProcessContext& ctx);
  Status receive(ProcessContext& ctx);
  void pass_on(ProcessContext& ctx, Decoded<Message>&& d, std::int64_t clock_offset);

  std::unique_ptr<Endpoint> endpoint_;
  WireLimits limits_;
  BridgeStats stats_;
  std::string node_name_, stats_file_;
  double loss_ = 0, latency_ms_ = 0, jitter_ms_ = 0;
  std::int64_t clock_skew_ns_ = 0;
  std::uint64_t logged_rejections_ = 0;
  std::chrono::steady_clock::time_point opened_;
};

/// World measurements (with the box when attached): Algorithm 1, steps 2-3.
class DdsMeasurementBridge : public DdsBridgeNode<WorldMeasurements> {
 public:
  static NodeDescriptor describe();
};
/// Self-poses: the formation controller's teammates.
class DdsPoseBridge : public DdsBridgeNode<PoseWithCovariance> {
 public:
  static NodeDescriptor describe();
};

}  // namespace mcdt::transport::dds
