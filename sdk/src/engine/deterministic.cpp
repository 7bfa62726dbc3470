// Deterministic scheduler: one thread, a discrete-event queue ordered by (time,
// insertion counter). Zero-service-time nodes run depth-first at the instant their
// trigger arrives; a node with a service time is busy until start + service_time, when
// its outputs are published. Nothing here reads a wall clock (except for progress
// reports), so the same spec and seed give the same sequence of process() calls.

#include <algorithm>
#include <deque>
#include <limits>

#include "engine/scheduler.hpp"

namespace mcdt::engine_detail {

namespace {

/// This scheduler's state of one node.
struct DetNode {
  bool busy = false;  ///< running, or waiting out its service time
  /// Per input port: packets of producers that a full `block` queue holds back; they
  /// move in, in order, as the consumer takes packets out. Nothing is lost.
  std::vector<std::deque<Packet>> blocked;
};

class DeterministicScheduler final : public Scheduler {
 public:
  DeterministicScheduler(Dataflow& flow, ProgressReporter& progress, std::optional<TimeNs> duration)
      : flow_(flow), progress_(progress), duration_(duration), nodes_(flow.size()) {
    for (std::uint32_t i = 0; i < flow.size(); ++i) nodes_[i].blocked.resize(flow.node(i).inputs.size());
  }

  void start() override;
  Status push(NodeState& n, std::uint32_t port, Packet packet, const std::string& where) override;
  Status step() override;
  void run_until(TimeNs t) override {
    if (run_events(t, true)) now_ = std::max(now_, t);
  }
  void run(std::optional<TimeNs> duration) override {
    const bool normal = duration ? run_events(*duration, false) : run_events(std::numeric_limits<TimeNs>::max(), true);
    if (normal && duration) now_ = std::max(now_, *duration);
  }
  TimeNs finish() override { return now_; }
  TimeNs now() const override { return now_; }
  std::unique_lock<std::mutex> lock_node(std::uint32_t) override { return {}; }  // one thread
  bool may_subscribe(bool) const override { return true; }
  void release_packets() override;

 private:
  void push_event(Event&& e);
  void schedule_tick(const NodeState& n, std::uint64_t k);
  /// Processes events with time < limit (or <= when inclusive). Returns false when
  /// stopped or halted.
  bool run_events(TimeNs limit, bool inclusive);
  void handle(Event& e);
  void drain_inbox();
  void maybe_progress();
  void publish(NodeState& producer, std::uint32_t port, Packet&& pkt);
  void deliver(NodeState& n, std::uint32_t port, Packet&& pkt, bool can_trigger);
  void try_start(NodeState& n);
  void start_run(NodeState& n, const WorkItem& item);
  void complete(NodeState& n);

  Dataflow& flow_;
  ProgressReporter& progress_;
  const std::optional<TimeNs> duration_;
  std::vector<DetNode> nodes_;
  TimeNs now_ = 0;
  std::uint64_t seq_ = 0;
  std::vector<Event> heap_;
  std::uint64_t events_since_progress_ = 0;
  // push() may come from any thread: packets wait here until the run loop takes them.
  std::mutex inbox_m_;
  std::vector<Event> inbox_;
  std::atomic<bool> inbox_flag_{false};
};

void DeterministicScheduler::push_event(Event&& e) {
  e.seq = ++seq_;
  heap_.push_back(std::move(e));
  std::push_heap(heap_.begin(), heap_.end(), EventLater{});
}

void DeterministicScheduler::schedule_tick(const NodeState& n, std::uint64_t k) {
  Event e;
  e.t = tick_time(n.def.tick_offset, n.def.tick_hz, k);
  e.kind = Event::kTick;
  e.node = n.def.index;
  e.k = k;
  push_event(std::move(e));
}

void DeterministicScheduler::start() {
  heap_.reserve(64 + 4 * flow_.size());
  drain_inbox();  // packets pushed before start() come first
  for (std::uint32_t i = 0; i < flow_.size(); ++i)
    if (flow_.node(i).def.ticking()) schedule_tick(flow_.node(i), 0);
}

Status DeterministicScheduler::push(NodeState& n, std::uint32_t port, Packet packet, const std::string&) {
  Event e;
  e.kind = Event::kDeliverIn;
  e.node = n.def.index;
  e.port = port;
  e.packet = std::move(packet);
  std::lock_guard<std::mutex> lk(inbox_m_);
  inbox_.push_back(std::move(e));
  inbox_flag_.store(true, std::memory_order_release);
  return OkStatus();
}

Status DeterministicScheduler::step() {
  drain_inbox();
  if (flow_.status().halted()) return flow_.status().status();
  if (heap_.empty()) return OutOfRange("step(): nothing left to do at t=" + std::to_string(seconds(now_)) + " s");
  (void)run_events(heap_.front().t, true);
  return flow_.status().status();
}

void DeterministicScheduler::drain_inbox() {
  if (!inbox_flag_.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lk(inbox_m_);
  for (auto& e : inbox_) {
    e.t = now_;
    push_event(std::move(e));
  }
  inbox_.clear();
  inbox_flag_.store(false, std::memory_order_release);
}

void DeterministicScheduler::maybe_progress() {
  if (!progress_.callback) return;
  if (++events_since_progress_ < 256) return;
  events_since_progress_ = 0;
  auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - progress_.last).count() < progress_.every) return;
  progress_.last = now;
  progress_.callback(Progress{now_, duration_, progress_.elapsed(now)});
}

bool DeterministicScheduler::run_events(TimeNs limit, bool inclusive) {
  for (;;) {
    if (flow_.status().halted() || flow_.status().stop_requested()) return false;
    drain_inbox();
    if (heap_.empty()) return true;
    const TimeNs t = heap_.front().t;
    if (inclusive ? t > limit : t >= limit) return true;
    std::pop_heap(heap_.begin(), heap_.end(), EventLater{});
    Event e = std::move(heap_.back());
    heap_.pop_back();
    if (e.t > now_) now_ = e.t;
    handle(e);
    maybe_progress();
  }
}

void DeterministicScheduler::handle(Event& e) {
  NodeState& n = flow_.node(e.node);
  switch (e.kind) {
    case Event::kTick:
      if (n.ended) return;
      // A tick that finds the source busy waits (newest tick wins) until it completes.
      n.pending_tick = true;
      n.pending_tick_k = e.k;
      try_start(n);
      if (!n.ended) schedule_tick(n, e.k + 1);
      return;
    case Event::kComplete:
      complete(n);
      try_start(n);
      return;
    case Event::kDeliverOut:
      publish(n, e.port, std::move(e.packet));
      return;
    case Event::kDeliverIn:
      deliver(n, e.port, std::move(e.packet), true);
      return;
  }
}

void DeterministicScheduler::publish(NodeState& producer, std::uint32_t port, Packet&& pkt) {
  flow_.fan_out(producer, port, std::move(pkt), [this](NodeState& c, std::uint32_t in, Packet&& p, bool may_trigger) {
    deliver(c, in, std::move(p), may_trigger);
  });
}

void DeterministicScheduler::deliver(NodeState& n, std::uint32_t port, Packet&& pkt, bool can_trigger) {
  const InputDef& d = n.def.inputs[port];
  InputState& p = n.inputs[port];
  for (auto& s : p.subscribers) s(pkt);
  if (d.kind == PortKind::kQueue && d.overflow == OverflowAction::kBlock && p.ring.full()) {
    // The producer would block: the packet waits in its output, nothing is lost.
    ++p.received;
    nodes_[n.def.index].blocked[port].push_back(std::move(pkt));
    return;
  }
  const bool trig = flow_.store_arrival(n, port, std::move(pkt)) && can_trigger;
  if (trig && !nodes_[n.def.index].busy) try_start(n);
}

void DeterministicScheduler::try_start(NodeState& n) {
  while (!nodes_[n.def.index].busy && !flow_.status().halted()) {
    WorkItem item = flow_.pick_work(n, true);
    if (item.kind == WorkItem::kNone) return;
    start_run(n, item);
  }
}

void DeterministicScheduler::start_run(NodeState& n, const WorkItem& item) {
  DetNode& dn = nodes_[n.def.index];
  dn.busy = true;
  flow_.prepare_inputs(n, item, now_);
  if (item.kind == WorkItem::kPort && !dn.blocked[item.port].empty()) {
    // A packet left the full block queue: the oldest waiting one moves in.
    std::deque<Packet>& waiting = dn.blocked[item.port];
    n.inputs[item.port].ring.push(std::move(waiting.front()), ++n.arrivals);
    waiting.pop_front();
  }
  Context& c = *n.ctx;
  Status st = n.instance->process(c);
  (void)flow_.finish_process(n, st);
  c.release_inputs();
  if (c.ended_stream()) n.ended = true;
  const TimeNs service = c.service_time(n.def.service_time);
  if (service > 0) {
    Event e;
    e.t = now_ + service;
    e.kind = Event::kComplete;
    e.node = n.def.index;
    push_event(std::move(e));  // outputs stay in the context until then
  } else {
    complete(n);
  }
}

void DeterministicScheduler::complete(NodeState& n) {
  Context& c = *n.ctx;
  // n stays busy while its outputs are dispatched, so nothing re-enters it.
  for (std::size_t i = 0; i < c.out.size(); ++i) {
    OutItem& o = c.out[i];
    if (o.delay > 0) {
      Event e;
      e.t = now_ + o.delay;
      e.kind = Event::kDeliverOut;
      e.node = n.def.index;
      e.port = o.port;
      e.packet = std::move(o.packet);
      push_event(std::move(e));
    } else {
      publish(n, o.port, std::move(o.packet));
    }
  }
  c.out.clear();
  nodes_[n.def.index].busy = false;
}

void DeterministicScheduler::release_packets() {
  heap_.clear();
  std::lock_guard<std::mutex> lk(inbox_m_);
  inbox_.clear();
  for (auto& n : nodes_)
    for (auto& b : n.blocked) b.clear();
}

}  // namespace

std::unique_ptr<Scheduler> make_deterministic_scheduler(Dataflow& flow, ProgressReporter& progress,
                                                        std::optional<TimeNs> duration) {
  return std::make_unique<DeterministicScheduler>(flow, progress, duration);
}

}  // namespace mcdt::engine_detail
