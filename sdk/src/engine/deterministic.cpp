// Deterministic scheduler: one thread, a discrete-event queue ordered by (time,
// insertion counter). Zero-service-time nodes run depth-first at the instant their
// trigger arrives; a node with a service time is busy until start + service_time, when
// its outputs are published. Nothing here reads a wall clock (except for progress
// reports), so the same spec and seed give the same sequence of process() calls.

#include <algorithm>
#include <limits>

#include "engine/engine_impl.hpp"

namespace mcdt::engine_detail {

void Runtime::det_push_event(Event&& e) {
  e.seq = ++det_seq;
  heap.push_back(std::move(e));
  std::push_heap(heap.begin(), heap.end(), EventLater{});
}

void Runtime::det_start() {
  heap.reserve(64 + 4 * nodes.size());
  det_drain_inbox();  // packets pushed before start() come first
  for (auto& np : nodes) {
    NodeRt& n = *np;
    if (!n.ticking) continue;
    Event e;
    e.t = tick_time(n.tick_offset, n.tick_hz, 0);
    e.kind = Event::kTick;
    e.node = n.index;
    e.k = 0;
    det_push_event(std::move(e));
  }
}

void Runtime::det_drain_inbox() {
  if (!inbox_flag.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lk(inbox_m);
  for (auto& e : inbox) {
    e.t = det_now;
    det_push_event(std::move(e));
  }
  inbox.clear();
  inbox_flag.store(false, std::memory_order_release);
}

void Runtime::maybe_progress() {
  if (!progress_cb) return;
  if (++events_since_progress < 256) return;
  events_since_progress = 0;
  auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_progress).count() < progress_every) return;
  last_progress = now;
  progress_cb(Progress{det_now, spec.duration, std::chrono::duration<double>(now - wall_start).count()});
}

bool Runtime::det_run_events(TimeNs limit, bool inclusive) {
  for (;;) {
    if (halted.load(std::memory_order_relaxed) || stop_requested.load(std::memory_order_relaxed)) return false;
    det_drain_inbox();
    if (heap.empty()) return true;
    const TimeNs t = heap.front().t;
    if (inclusive ? t > limit : t >= limit) return true;
    std::pop_heap(heap.begin(), heap.end(), EventLater{});
    Event e = std::move(heap.back());
    heap.pop_back();
    if (e.t > det_now) det_now = e.t;
    det_handle(e);
    maybe_progress();
  }
}

void Runtime::det_handle(Event& e) {
  NodeRt& n = *nodes[e.node];
  switch (e.kind) {
    case Event::kTick: {
      if (n.ended) return;
      // A tick that finds the source busy waits (newest tick wins) until it completes.
      n.pending_tick = true;
      n.pending_tick_k = e.k;
      det_try_start(n);
      if (!n.ended) {
        Event next;
        next.t = tick_time(n.tick_offset, n.tick_hz, e.k + 1);
        next.kind = Event::kTick;
        next.node = n.index;
        next.k = e.k + 1;
        det_push_event(std::move(next));
      }
      return;
    }
    case Event::kComplete:
      det_complete(n);
      det_try_start(n);
      return;
    case Event::kDeliverOut:
      det_publish(n, e.port, std::move(e.packet));
      return;
    case Event::kDeliverIn:
      det_deliver(n, e.port, std::move(e.packet), true);
      return;
  }
}

void Runtime::det_publish(NodeRt& producer, std::uint32_t port, Packet&& pkt) {
  fan_out(producer, port, std::move(pkt), [this](NodeRt& c, std::uint32_t in, Packet&& p, bool may_trigger) {
    det_deliver(c, in, std::move(p), may_trigger);
  });
}

void Runtime::det_deliver(NodeRt& n, std::uint32_t port, Packet&& pkt, bool can_trigger) {
  InPort& p = n.inputs[port];
  for (auto& s : p.subscribers) s(pkt);
  if (p.kind == PortKind::kQueue && p.overflow == OverflowAction::kBlock && p.ring.full()) {
    // The producer would block: the packet waits in its output, nothing is lost.
    ++p.received;
    p.blocked.push_back(std::move(pkt));
    return;
  }
  const bool trig = store_arrival(n, port, std::move(pkt)) && can_trigger;
  if (trig && !n.busy) det_try_start(n);
}

void Runtime::det_try_start(NodeRt& n) {
  while (!n.busy && !halted.load(std::memory_order_relaxed)) {
    WorkItem item = pick_work(n);
    if (item.kind == WorkItem::kNone) return;
    det_start_run(n, item);
  }
}

void Runtime::det_start_run(NodeRt& n, const WorkItem& item) {
  n.busy = true;
  prepare_inputs(n, item, det_now);
  Context& c = *n.ctx;
  Status st = n.instance->process(c);
  (void)finish_process(n, st);
  c.release_inputs();
  if (c.eos_) n.ended = true;
  const TimeNs service = c.has_override_ ? c.service_override_ : n.service_time;
  if (service > 0) {
    Event e;
    e.t = det_now + service;
    e.kind = Event::kComplete;
    e.node = n.index;
    det_push_event(std::move(e));  // outputs stay in the context until then
  } else {
    det_complete(n);
  }
}

void Runtime::det_complete(NodeRt& n) {
  Context& c = *n.ctx;
  // n stays busy while its outputs are dispatched, so nothing re-enters it.
  for (std::size_t i = 0; i < c.out.size(); ++i) {
    OutItem& o = c.out[i];
    if (o.delay > 0) {
      Event e;
      e.t = det_now + o.delay;
      e.kind = Event::kDeliverOut;
      e.node = n.index;
      e.port = o.port;
      e.packet = std::move(o.packet);
      det_push_event(std::move(e));
    } else {
      det_publish(n, o.port, std::move(o.packet));
    }
  }
  c.out.clear();
  n.busy = false;
}

}  // namespace mcdt::engine_detail
