#pragma once
// Private runtime of mcdt::Engine. Not installed; see docs/architecture.md.
//
// One Runtime owns the graph (NodeRt per node, ports resolved to indices), the
// deterministic event queue and, in realtime mode, the executors and the timer thread.
// Both schedulers share the port logic in ports.cpp (store_arrival / pick_work /
// prepare_inputs), so a policy behaves the same in both modes.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mcdt/engine.hpp"

namespace mcdt::engine_detail {

// ---------------------------------------------------------------------------------------
// Small helpers

/// FNV-1a 64: portable, fixed hash (std::hash is implementation-defined).
std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = 14695981039346656037ull);
/// Per-node seed: FNV-1a over the run seed (8 bytes, little-endian) then the node name.
std::uint64_t node_seed(std::uint64_t run_seed, const std::string& node_name);
/// Time of tick k: offset + round(k * 1e9 / hz), computed from k (no accumulated drift).
TimeNs tick_time(TimeNs offset, double hz, std::uint64_t k);
/// Steady clock in ns.
inline TimeNs steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// A port's message type, parsed from "name/version" once so that checking an emitted
/// packet is an int compare plus a short memcmp.
struct TypeId {
  std::string id;
  std::string name;
  int version = 0;
  static TypeId parse(const std::string& id);
  bool matches(const MessageType& t) const { return t.version == version && t.name == name; }
};

/// Fixed-capacity FIFO of packets with their arrival order; no allocation after reset().
class PacketRing {
 public:
  void reset(std::size_t capacity) {
    cap_ = capacity < 1 ? 1 : capacity;
    buf_.assign(cap_, Packet());
    seq_.assign(cap_, 0);
    head_ = count_ = 0;
  }
  std::size_t capacity() const { return cap_; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == cap_; }
  void push(Packet p, std::uint64_t seq) {
    std::size_t i = head_ + count_;
    if (i >= cap_) i -= cap_;
    buf_[i] = std::move(p);
    seq_[i] = seq;
    ++count_;
  }
  Packet pop() {
    Packet p = std::move(buf_[head_]);
    buf_[head_] = Packet();
    if (++head_ == cap_) head_ = 0;
    --count_;
    return p;
  }
  const Packet& front() const { return buf_[head_]; }
  std::uint64_t front_seq() const { return seq_[head_]; }
  void clear() {
    while (!empty()) (void)pop();
  }

 private:
  std::vector<Packet> buf_;
  std::vector<std::uint64_t> seq_;
  std::size_t cap_ = 1, head_ = 0, count_ = 0;
};

// ---------------------------------------------------------------------------------------
// Graph

enum class PortKind : std::uint8_t { kTrigger, kLatest, kQueue, kSync, kFeedback };

struct InPort {
  std::string name;
  TypeId type;
  PortKind kind = PortKind::kLatest;
  bool triggers = false;  ///< trigger, queue, sync
  bool external = false;  ///< fed by Engine::push()
  OverflowAction overflow = OverflowAction::kDropOldest;
  std::optional<TimeNs> max_staleness;
  PacketRing ring;
  bool unread = false;         ///< latest/feedback: the slot holds a packet no run has seen
  bool stale_counted = false;  ///< feedback: this slot's packet was already counted stale
  std::deque<Packet> blocked;  ///< deterministic queue/block: packets waiting in the producer
  std::uint64_t received = 0, dropped = 0, stale = 0;
  std::vector<Engine::Subscriber> subscribers;  ///< packets as delivered
};

struct Edge {
  std::uint32_t node = 0;
  std::uint32_t port = 0;
  RobotFilter accept = RobotFilter::kAll;
  bool feedback = false;
};

struct OutPort {
  std::string name;
  TypeId type;
  std::vector<Edge> edges;
  std::vector<Engine::Subscriber> subscribers;
};

struct OutItem {
  std::uint32_t port = 0;
  TimeNs delay = 0;
  Packet packet;
};

/// What starts one run: a tick, one trigger/queue packet, or one sync match.
struct WorkItem {
  enum Kind : std::uint8_t { kNone, kTick, kPort, kSync } kind = kNone;
  std::uint32_t port = 0;
};

class Runtime;
struct NodeRt;

/// The engine's ProcessContext: one per node, reused by every run (a node never runs
/// concurrently with itself), buffers preallocated.
class Context final : public ProcessContext {
 public:
  Context(Runtime* rt, NodeRt* node);

  TimeNs now() const override;
  const Stamp& stamp() const override { return stamp_; }
  bool is_tick() const override { return tick_; }
  Packet input(const std::string& port) const override { return input_ref(port); }
  void emit_packet(const std::string& port, Packet packet) override;
  void emit_packet_after(const std::string& port, Packet packet, TimeNs delay) override;
  Status did_not_run(const std::string& reason) override;
  void set_service_time(TimeNs t) override {
    service_override_ = t < 0 ? 0 : t;
    has_override_ = true;
  }
  void end_of_stream() override { eos_ = true; }
  std::mt19937_64& rng() override;

  // --- engine side ---
  void begin(TimeNs now, bool tick) {
    now_ = now;
    tick_ = tick;
    dnr_ = eos_ = has_override_ = false;
    service_override_ = 0;
  }
  void release_inputs() {
    for (auto& p : in) p = Packet();
  }

  std::vector<Packet> in;    ///< this run's visible packet per input port
  std::vector<OutItem> out;  ///< emitted this run, dispatched at completion
  Stamp stamp_{};
  TimeNs now_ = 0;
  bool tick_ = false, dnr_ = false, eos_ = false, has_override_ = false;
  TimeNs service_override_ = 0;
  std::string emit_error;  ///< first bad emit of this run (unknown port / wrong type)

 protected:
  const Packet& input_ref(const std::string& port) const override;

 private:
  void add_output(const std::string& port, Packet packet, TimeNs delay);
  Runtime* rt_;
  NodeRt* node_;
};

enum class RtState : std::uint8_t { kIdle, kScheduled, kRunning };

struct NodeRt {
  std::uint32_t index = 0;
  std::string name, type;
  std::uint32_t robot_id = 0;
  const NodeSpec* spec = nullptr;
  NodeInstance instance;
  NodeContext nctx;
  std::vector<InPort> inputs;
  std::vector<OutPort> outputs;
  std::vector<std::uint32_t> sync_ports;
  TimeNs sync_tolerance = 0;
  ErrorPolicy on_error = ErrorPolicy::kStop;
  TimeNs service_time = 0;
  double tick_hz = 0.0;
  TimeNs tick_offset = 0;
  bool ticking = false;
  bool ended = false;   ///< end_of_stream() called
  bool opened = false;
  bool pending_tick = false;
  std::uint64_t pending_tick_k = 0;
  std::mt19937_64 rng;
  std::uint64_t runs = 0, dnr = 0, errors = 0, emitted = 0;
  std::uint64_t arrivals = 0;  ///< arrival order across this node's ports
  std::uint32_t executor = 0;
  std::unique_ptr<Context> ctx;

  // deterministic
  bool busy = false;
  // realtime (guarded by m)
  std::mutex m;
  std::condition_variable space_cv;
  RtState state = RtState::kIdle;
  int blocked_waiters = 0;
  bool tick_hold = false;  ///< holds one unit of Runtime::active_ until it ends
};

// ---------------------------------------------------------------------------------------
// Scheduled work: the deterministic event queue and the realtime timer share one item
// type and one order, (time, insertion counter). The realtime timer uses kTick and
// kDeliverOut (a delayed emit) only.

struct Event {
  enum Kind : std::uint8_t { kTick, kComplete, kDeliverOut, kDeliverIn };
  TimeNs t = 0;
  std::uint64_t seq = 0;
  Kind kind = kTick;
  std::uint32_t node = 0;
  std::uint32_t port = 0;
  std::uint64_t k = 0;
  Packet packet;
};
struct EventLater {
  bool operator()(const Event& a, const Event& b) const {
    return a.t != b.t ? a.t > b.t : a.seq > b.seq;
  }
};

// ---------------------------------------------------------------------------------------
// Realtime

/// A FIFO of node indices that grows (amortised) and never shrinks: no allocation in
/// steady state.
class IndexQueue {
 public:
  bool empty() const { return count_ == 0; }
  void push(std::uint32_t v) {
    if (count_ == buf_.size()) grow();
    std::size_t i = head_ + count_;
    if (i >= buf_.size()) i -= buf_.size();
    buf_[i] = v;
    ++count_;
  }
  std::uint32_t pop() {
    std::uint32_t v = buf_[head_];
    if (++head_ == buf_.size()) head_ = 0;
    --count_;
    return v;
  }

 private:
  void grow() {
    std::vector<std::uint32_t> nb(buf_.empty() ? 64 : buf_.size() * 2);
    for (std::size_t i = 0; i < count_; ++i) nb[i] = buf_[(head_ + i) % buf_.size()];
    buf_ = std::move(nb);
    head_ = 0;
  }
  std::vector<std::uint32_t> buf_;
  std::size_t head_ = 0, count_ = 0;
};

struct Executor {
  std::string name;
  int threads = 1;
  std::mutex m;
  std::condition_variable cv;
  IndexQueue q;
  bool stop = false;
  std::vector<std::thread> workers;
};

using TimerItem = Event;

// ---------------------------------------------------------------------------------------

class Runtime {
 public:
  // Declared first: destroyed last, after every node and packet (libraries unload last).
  std::shared_ptr<PluginRegistry> registry;
  PipelineSpec spec;
  std::vector<std::unique_ptr<NodeRt>> nodes;
  std::vector<std::uint32_t> topo;  ///< graph order over non-feedback edges
  std::vector<std::unique_ptr<Executor>> executors;

  ~Runtime();

  static Result<std::unique_ptr<Runtime>> build(PipelineSpec spec, std::shared_ptr<PluginRegistry> registry,
                                                bool default_threads_set);

  Status start();
  Status push(const std::string& node_port, Packet packet);
  Status subscribe(const std::string& node_port, Engine::Subscriber cb);
  Status step();
  Status run_until(TimeNs t);
  RunSummary run();
  void stop();
  void set_progress(std::function<void(const Progress&)> cb, double every);
  TimeNs now() const;
  RunSummary summary() const;
  bool realtime() const { return spec.mode == SchedulerMode::kRealtime; }

  // --- shared by both schedulers (ports.cpp) ---
  /// Stores a delivered packet per the port's policy and counts drops. Does not handle a
  /// full queue/block port (the callers do). Returns whether the packet may start a run.
  bool store_arrival(NodeRt& n, std::uint32_t port, Packet&& pkt);
  WorkItem pick_work(NodeRt& n) const;
  /// Moves the run's packets into n.ctx->in and sets the run's stamp.
  void prepare_inputs(NodeRt& n, const WorkItem& item, TimeNs now);
  /// Classifies a finished process() call, records errors; returns false when the run
  /// failed (its outputs are discarded).
  bool finish_process(NodeRt& n, const Status& st);
  void halt(Status st);
  static bool accepts(RobotFilter f, std::uint32_t packet_robot, std::uint32_t node_robot) {
    return f == RobotFilter::kAll || (f == RobotFilter::kOwn) == (packet_robot == node_robot);
  }

  // --- deterministic (deterministic.cpp) ---
  void det_push_event(Event&& e);
  void det_start();
  void det_handle(Event& e);
  /// Hands a published packet to the port's subscribers, then along every edge whose
  /// robot filter accepts it: deliver(consumer, port, packet, may_trigger). The last
  /// edge gets the packet moved, the others a copy (one reference count each).
  template <class Deliver>
  void fan_out(NodeRt& producer, std::uint32_t port, Packet&& pkt, Deliver&& deliver) {
    OutPort& o = producer.outputs[port];
    for (auto& s : o.subscribers) s(pkt);
    const std::size_t ne = o.edges.size();
    for (std::size_t i = 0; i < ne; ++i) {
      const Edge& e = o.edges[i];
      NodeRt& c = *nodes[e.node];
      if (!accepts(e.accept, pkt.stamp().robot_id, c.robot_id)) continue;
      deliver(c, e.port, i + 1 == ne ? std::move(pkt) : Packet(pkt), !e.feedback);
    }
  }

  void det_publish(NodeRt& producer, std::uint32_t port, Packet&& pkt);
  void det_deliver(NodeRt& n, std::uint32_t port, Packet&& pkt, bool can_trigger);
  void det_try_start(NodeRt& n);
  void det_start_run(NodeRt& n, const WorkItem& item);
  void det_complete(NodeRt& n);
  /// Processes events with time < limit (or <= when inclusive). Returns false when
  /// stopped or halted.
  bool det_run_events(TimeNs limit, bool inclusive);
  void det_drain_inbox();
  void maybe_progress();

  // --- realtime (realtime.cpp) ---
  void rt_start();
  void rt_shutdown();
  void rt_worker(std::uint32_t executor);
  void rt_timer();
  void rt_exec_task(std::uint32_t node);
  void rt_run_node(NodeRt& n);
  void rt_publish(NodeRt& producer, std::uint32_t port, Packet&& pkt);
  void rt_deliver(NodeRt& n, std::uint32_t port, Packet&& pkt, bool can_trigger);
  void rt_post(NodeRt& n);
  bool rt_timer_push(TimerItem&& item);  ///< false once the timer stopped
  void rt_release();  ///< one unit of outstanding work done
  bool rt_wait_until(std::optional<TimeNs> deadline);

  // --- lifecycle ---
  void close_nodes();
  void finish();  ///< end of run(): shutdown threads, close nodes

  // state
  bool started = false;
  Status start_status;
  bool finished = false;
  std::atomic<bool> stop_requested{false};
  std::atomic<bool> halted{false};    ///< an error policy stop: no new runs
  std::atomic<bool> stopping{false};  ///< realtime shutdown in progress
  mutable std::mutex status_m;
  Status stop_status;
  std::vector<NodeError> errors;
  static constexpr std::size_t kMaxErrorsKept = 1000;

  std::function<void(const Progress&)> progress_cb;
  double progress_every = 0.5;
  std::chrono::steady_clock::time_point wall_start{};
  std::chrono::steady_clock::time_point last_progress{};
  std::uint64_t events_since_progress = 0;
  double wall_seconds = 0.0;
  TimeNs end_time = 0;

  // deterministic
  TimeNs det_now = 0;
  std::uint64_t det_seq = 0;
  std::vector<Event> heap;
  std::mutex inbox_m;
  std::vector<Event> inbox;
  std::atomic<bool> inbox_flag{false};

  // realtime
  TimeNs rt_t0 = 0;  ///< steady time of start()
  std::atomic<std::int64_t> active{0};
  std::mutex run_m;
  std::condition_variable run_cv;
  std::mutex timer_m;
  std::condition_variable timer_cv;
  std::vector<TimerItem> timer_heap;
  std::uint64_t timer_seq = 0;
  bool timer_stop = false;
  std::thread timer_thread;
  bool rt_threads_running = false;
  std::vector<std::pair<std::uint32_t, std::pair<std::uint32_t, Packet>>> prestart_pushes;
};

}  // namespace mcdt::engine_detail
