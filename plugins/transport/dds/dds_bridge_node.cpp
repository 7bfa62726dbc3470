#include "dds_bridge_node.hpp"

#include <chrono>
#include <cmath>
#include <random>

#include <fmt/core.h>

#include <mcdt/log.hpp>

#include "wire_clock.hpp"

namespace mcdt::transport::dds {

namespace {

/// What differs between the shared message types.
template <class Message>
struct Wire;

template <>
struct Wire<WorldMeasurements> {
  using Sample = mcdt_wire_WorldMeasurements;
  static const dds_topic_descriptor_t* type() { return &mcdt_wire_WorldMeasurements_desc; }
  static DecodeResult<WorldMeasurements> decode(const void* s, const WireLimits& l) {
    return decode_measurements(*static_cast<const Sample*>(s), l);
  }
  static Status write(Endpoint& ep, const WorldMeasurements& m, const Stamp& unix_stamp, std::int64_t now,
                      const std::string& team) {
    auto encoded = encode_measurements(m, unix_stamp, now, team);
    return ep.write(&encoded->sample);
  }
};

template <>
struct Wire<PoseWithCovariance> {
  using Sample = mcdt_wire_PoseSample;
  static const dds_topic_descriptor_t* type() { return &mcdt_wire_PoseSample_desc; }
  static DecodeResult<PoseWithCovariance> decode(const void* s, const WireLimits& l) {
    return decode_pose(*static_cast<const Sample*>(s), l);
  }
  static Status write(Endpoint& ep, const PoseWithCovariance& p, const Stamp& unix_stamp, std::int64_t now,
                      const std::string& team) {
    const Sample sample = encode_pose(p, unix_stamp, now, team);
    return ep.write(&sample);
  }
};

constexpr std::uint64_t kRejectionsLogged = 5;  // the first few with their reason, then the summary
/// A median publish-to-take latency outside [-kClockSuspectMs, +kClockSuspectMs] on a
/// network whose real latency is milliseconds means the two clocks disagree.
constexpr double kClockSuspectMs = 50.0;

}  // namespace

template <class Message>
NodeDescriptor DdsBridgeNode<Message>::describe_as(const char* type_name, const char* what, const char* topic,
                                                   int history_depth) {
  return NodeDescriptor(type_name, NodeKind::kTransport,
                        std::string("Eclipse Cyclone DDS bridge for ") + what +
                            ": publishes this robot's packets, emits the teammates' (checked, stamps kept). "
                            "Realtime mode; set tick_hz (how often it takes received samples).")
      .optional_input(kIn, "this robot's packets to publish (policy: queue, accept: own)")
      .output(kOut, "teammates' packets, original stamps, in arrival order")
      .param(ParamSpec::Int("domain_id").def(0).range(0, 230).doc("DDS domain id"))
      .param(ParamSpec::String("team").def("mcdt").doc("team name: the DDS partition; other teams are not seen"))
      .param(ParamSpec::String("topic").def(topic).doc("DDS topic name"))
      .param(ParamSpec::String("reliability").def("best_effort").one_of({"best_effort", "reliable"})
          .doc("best_effort: a late sample is worth less than the next one; reliable: resent until acknowledged"))
      .param(ParamSpec::Int("history_depth").def(history_depth).range(1, 10000)
          .doc("KEEP_LAST depth per sending robot"))
      .param(ParamSpec::String("network").def("loopback").one_of({"loopback", "system"})
          .doc("loopback: 127.0.0.1 only, no multicast; system: Cyclone's config ($CYCLONEDDS_URI)"))
      .param(ParamSpec::Int("max_participants").def(32).range(1, 120)
          .doc("loopback: DDS participants on the host discovery probes"))
      .param(ParamSpec::DoubleList("robot_ids").def(std::vector<double>{}).range(1.0, 4294967295.0)
          .doc("teammates' robot ids accepted (empty: any id but our own)"))
      .param(ParamSpec::Int("max_measurements").def(32).range(0, 100000)
          .doc("larger samples are rejected as oversized"))
      .param(ParamSpec::Double("max_time_difference_s").def(60.0).range(0.0, 1e6)
          .doc("stamps further than this from our clock are malformed (0: unchecked), s"))
      .param(ParamSpec::Double("loss").def(0.0).range(0.0, 1.0)
          .doc("fault model: probability a received sample is dropped"))
      .param(ParamSpec::Double("latency_ms").def(0.0).range(0.0, 60000.0)
          .doc("fault model: added delay of received samples, ms"))
      .param(ParamSpec::Double("jitter_ms").def(0.0).range(0.0, 60000.0)
          .doc("fault model: stddev of an extra half-normal delay, ms"))
      .param(ParamSpec::Double("clock_offset_ms").def(0.0).range(-1e6, 1e6)
          .doc("fault injection: error added to this robot's clock on outgoing stamps, ms"))
      .param(ParamSpec::String("stats_file").def("").doc("write the counters as JSON here at the end (empty: no)"))
      .param(ParamSpec::String("security").def("")
          .doc("DDS Security: directory from scripts/make_dds_security.sh; this robot authenticates "
               "as robot<id> (empty: no security)"));
}

template <class Message>
Status DdsBridgeNode<Message>::open(const Params& p, const NodeContext& context) {
  if (context.deterministic)
    return FailedPrecondition("the dds transport needs realtime mode (`mode: realtime` or --mode realtime)");
  EndpointOptions o;
  o.domain_id = static_cast<std::uint32_t>(p.get<std::int64_t>("domain_id"));
  o.team = p.get<std::string>("team");
  o.topic = p.get<std::string>("topic");
  o.reliable = p.get<std::string>("reliability") == "reliable";
  o.history_depth = static_cast<int>(p.get<std::int64_t>("history_depth"));
  o.network = p.get<std::string>("network") == "system" ? Network::kSystem : Network::kLoopback;
  o.max_participants = static_cast<int>(p.get<std::int64_t>("max_participants"));
  o.security_dir = p.get<std::string>("security");
  o.security_robot_id = context.robot_id;
  limits_ = WireLimits{};
  limits_.team = o.team;
  limits_.own_robot_id = context.robot_id;
  for (double id : p.get<std::vector<double>>("robot_ids"))
    if (static_cast<std::uint32_t>(id) != context.robot_id) limits_.known_robot_ids.push_back(static_cast<std::uint32_t>(id));
  limits_.max_measurements = static_cast<std::uint32_t>(p.get<std::int64_t>("max_measurements"));
  limits_.max_time_difference_ns = from_seconds(p.get<double>("max_time_difference_s"));
  loss_ = p.get<double>("loss");
  latency_ms_ = p.get<double>("latency_ms");
  jitter_ms_ = p.get<double>("jitter_ms");
  clock_skew_ns_ = from_millis(p.get<double>("clock_offset_ms"));
  stats_file_ = p.get<std::string>("stats_file");
  node_name_ = context.node_name;
  stats_ = BridgeStats{};
  auto ep = Endpoint::open(Wire<Message>::type(), o);
  if (!ep) return ep.status();
  endpoint_ = std::move(*ep);
  opened_ = std::chrono::steady_clock::now();
  return OkStatus();
}

template <class Message>
Status DdsBridgeNode<Message>::process(ProcessContext& ctx) {
  return ctx.is_tick() ? receive(ctx) : publish(ctx);
}

template <class Message>
Status DdsBridgeNode<Message>::publish(ProcessContext& ctx) {
  const Message* m = ctx.get(kIn);
  if (!m) return ctx.did_not_run("no packet");
  Stamp s = ctx.stamp();
  s.capture_time = to_unix(s.capture_time, unix_minus_steady_ns(), clock_skew_ns_);
  // A skewed clock is skewed for both stamps: the receiver sees it as a latency off by it.
  if (Status st = Wire<Message>::write(*endpoint_, *m, s, unix_now_ns() + clock_skew_ns_, limits_.team); !st.ok()) {
    ++stats_.publish_errors;  // a network error must not stop the robot: it keeps its own track
    return ctx.did_not_run(st.message());
  }
  ++stats_.published;
  return OkStatus();
}

template <class Message>
Status DdsBridgeNode<Message>::receive(ProcessContext& ctx) {
  const std::int64_t offset = unix_minus_steady_ns();
  limits_.now_unix_ns = unix_now_ns();
  auto taken = endpoint_->take(1024, [&](const void* sample) {
    auto decoded = Wire<Message>::decode(sample, limits_);
    if (auto* bad = std::get_if<Rejection>(&decoded)) {
      stats_.reject(bad->reason);
      if (++logged_rejections_ <= kRejectionsLogged)
        mcdt::log(LogLevel::kWarning, node_name_ + ": dropped a received sample (" + to_string(bad->reason) +
                                          "): " + bad->detail);
      return;
    }
    pass_on(ctx, std::get<Decoded<Message>>(std::move(decoded)), offset);
  });
  if (!taken) return taken.status();
  return *taken == 0 ? ctx.did_not_run("nothing received") : OkStatus();
}

template <class Message>
void DdsBridgeNode<Message>::pass_on(ProcessContext& ctx, Decoded<Message>&& d, std::int64_t offset) {
  if (stats_.accepted++ == 0) {
    stats_.first_accept_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
    stats_.first_accept_unix_s = static_cast<double>(unix_now_ns()) * 1e-9;
  }
  stats_.add_latency(static_cast<double>(unix_now_ns() - d.publish_time_unix_ns) * 1e-6);
  auto& rng = ctx.rng();
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double u = uni(rng), g = gauss(rng);  // both always drawn, as in measurement_link
  if (u < loss_) {
    ++stats_.lost_by_fault_model;
    return;
  }
  Stamp s = d.stamp;
  s.capture_time = from_unix(s.capture_time, offset);
  Packet pkt = make_packet(std::move(d.message), s);
  const double delay_ms = latency_ms_ + std::abs(g) * jitter_ms_;
  if (delay_ms > 0)
    ctx.emit_packet_after(kOut, std::move(pkt), from_millis(delay_ms));
  else
    ctx.emit_packet(kOut, std::move(pkt));
}

template <class Message>
void DdsBridgeNode<Message>::close() {
  endpoint_.reset();
  const LogLevel level = stats_.rejected_total() || stats_.publish_errors ? LogLevel::kWarning : LogLevel::kInfo;
  mcdt::log(level, node_name_ + ": " + stats_.summary());
  const double p50 = quantile(stats_.latency_ms, 0.5);
  if (std::abs(p50) > kClockSuspectMs)
    mcdt::log(LogLevel::kWarning,
              fmt::format("{}: median publish-to-receive latency {:.1f} ms: the senders' clocks and ours probably "
                          "disagree by about that much (stamps are system time; docs/distributed.md, Time)",
                          node_name_, p50));
  if (!stats_file_.empty())
    if (Status st = write_text_file(stats_file_, stats_.json()); !st.ok())
      mcdt::log(LogLevel::kError, node_name_ + ": " + st.message());
}

template class DdsBridgeNode<WorldMeasurements>;
template class DdsBridgeNode<PoseWithCovariance>;

NodeDescriptor DdsMeasurementBridge::describe() {
  return describe_as("dds_world_measurements", "world measurements (mcdt.WorldMeasurements)", "mcdt_world_measurements", 8);
}
NodeDescriptor DdsPoseBridge::describe() {
  return describe_as("dds_pose", "self-poses (mcdt.Pose)", "mcdt_pose", 1);
}

}  // namespace mcdt::transport::dds
