#pragma once
// What both schedulers share: the nodes' mutable state, the port policies that move
// packets in and out of it (ports.cpp), and the run's stop/error state. A scheduler
// decides when and on which thread a node runs; the Dataflow decides what it sees.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "engine/graph.hpp"
#include "engine/node_state.hpp"

namespace mcdt::engine_detail {

/// The run's outcome so far: the first stopping error, the node errors kept, and the
/// stop requests. Thread-safe. `wake` is signalled on every stop so that a thread waiting
/// in run() notices.
class RunStatus {
 public:
  static constexpr std::size_t kMaxErrorsKept = 1000;

  /// Stops the run with `st` (the first one wins): no new runs start.
  void halt(Status st);
  void record_error(NodeError e);
  void request_stop();
  bool halted() const { return halted_.load(std::memory_order_relaxed); }
  bool stop_requested() const { return stop_requested_.load(std::memory_order_relaxed); }
  Status status() const;
  std::vector<NodeError> errors() const;

  std::mutex wake_m;
  std::condition_variable wake;

 private:
  mutable std::mutex m_;
  Status stop_status_;
  std::vector<NodeError> errors_;
  std::atomic<bool> halted_{false};
  std::atomic<bool> stop_requested_{false};
};

/// Progress reports to the application, about every `every` wall seconds.
struct ProgressReporter {
  std::function<void(const Progress&)> callback;
  double every = 0.5;
  std::chrono::steady_clock::time_point wall_start{};
  std::chrono::steady_clock::time_point last{};
  double elapsed(std::chrono::steady_clock::time_point now) const {
    return std::chrono::duration<double>(now - wall_start).count();
  }
};

/// What starts one run: a tick, one trigger/queue packet, or one sync match.
struct WorkItem {
  enum Kind : std::uint8_t { kNone, kTick, kPort, kSync } kind = kNone;
  std::uint32_t port = 0;
};

class Dataflow {
 public:
  Dataflow(const Graph& graph, RunStatus& status) : graph_(graph), status_(status) {}

  /// Creates every node's state and its node object; fails when a factory does.
  Status create_nodes(PluginRegistry& registry, bool realtime);

  const Graph& graph() const { return graph_; }
  RunStatus& status() { return status_; }
  std::size_t size() const { return nodes_.size(); }
  NodeState& node(std::uint32_t i) { return *nodes_[i]; }
  const NodeState& node(std::uint32_t i) const { return *nodes_[i]; }

  /// Stores a delivered packet per the port's policy and counts drops. Does not handle a
  /// full queue/block port (the schedulers do). Returns whether it may start a run.
  bool store_arrival(NodeState& n, std::uint32_t port, Packet&& pkt);
  /// The next run of `n`, oldest arrival first; a pending tick first when `ticks`.
  WorkItem pick_work(const NodeState& n, bool ticks) const;
  /// Moves the run's packets into n.ctx->in and sets the run's stamp.
  void prepare_inputs(NodeState& n, const WorkItem& item, TimeNs now);
  /// Classifies a finished process() call and counts it; records errors and applies the
  /// node's error policy. Returns false when the run failed (its outputs are discarded).
  bool finish_process(NodeState& n, const Status& st);

  static bool accepts(RobotFilter f, std::uint32_t packet_robot, std::uint32_t node_robot) {
    return f == RobotFilter::kAll || (f == RobotFilter::kOwn) == (packet_robot == node_robot);
  }
  /// Hands a published packet to the port's subscribers, then along every edge whose
  /// robot filter accepts it: deliver(consumer, port, packet, may_trigger). The last
  /// edge gets the packet moved, the others a copy (one reference count each).
  template <class Deliver>
  void fan_out(NodeState& producer, std::uint32_t port, Packet&& pkt, Deliver&& deliver) {
    for (auto& s : producer.output_subscribers[port]) s(pkt);
    const std::vector<Edge>& edges = producer.def.outputs[port].edges;
    const std::size_t ne = edges.size();
    for (std::size_t i = 0; i < ne; ++i) {
      const Edge& e = edges[i];
      NodeState& c = *nodes_[e.node];
      if (!accepts(e.accept, pkt.stamp().robot_id, c.def.robot_id)) continue;
      deliver(c, e.port, i + 1 == ne ? std::move(pkt) : Packet(pkt), !e.feedback);
    }
  }

  /// Releases every packet the nodes hold (before the nodes, whose code made them).
  void release_packets();
  void destroy_nodes() { nodes_.clear(); }

 private:
  const Graph& graph_;
  RunStatus& status_;
  std::vector<std::unique_ptr<NodeState>> nodes_;
};

}  // namespace mcdt::engine_detail
