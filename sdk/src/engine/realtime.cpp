// Realtime scheduler: named executors (thread pools), a timer thread for source ticks and
// delayed emits, steady clock.
//
// Each node has a state under its mutex: idle, scheduled (a task for it is in its
// executor's queue) or running (one thread owns it). Only the owner calls process(), so a
// node never runs concurrently with itself; packets that arrive meanwhile go into its
// ports by policy, and the owner loops until no triggering work is left. A producer that
// finds an idle consumer on its own executor runs it inline (bounded depth) instead of
// posting it, so a hop costs a mutex and a virtual call, not a thread hand-off.
//
// `active` counts outstanding work: claimed nodes, pending delayed emits and ticking
// sources that have not ended. A claim is taken before the claimer's own unit is
// released, so `active` reaches zero only when the graph is quiet.

#include <algorithm>

#include "engine/engine_impl.hpp"

namespace mcdt::engine_detail {

namespace {
constexpr int kMaxInlineDepth = 32;
constexpr auto kBlockWaitSlice = std::chrono::milliseconds(2);

struct ThreadState {
  const Runtime* rt = nullptr;
  int executor = -1;
  int depth = 0;
};
thread_local ThreadState tl;

std::chrono::steady_clock::time_point to_tp(TimeNs t) {
  return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(t));
}
}  // namespace

void Runtime::rt_release() {
  if (active.fetch_sub(1, std::memory_order_acq_rel) == 1) {
    std::lock_guard<std::mutex> lk(run_m);
    run_cv.notify_all();
  }
}

bool Runtime::rt_timer_push(TimerItem&& item) {
  bool front;
  {
    std::lock_guard<std::mutex> lk(timer_m);
    if (timer_stop) return false;  // shutting down: the caller drops it
    item.seq = ++timer_seq;
    timer_heap.push_back(std::move(item));
    std::push_heap(timer_heap.begin(), timer_heap.end(), EventLater{});
    front = timer_heap.front().seq == timer_seq;
  }
  if (front) timer_cv.notify_one();
  return true;
}

void Runtime::rt_start() {
  rt_t0 = steady_now();
  timer_heap.reserve(16 + nodes.size());
  for (auto& np : nodes) {
    NodeRt& n = *np;
    if (!n.ticking) continue;
    n.tick_hold = true;
    active.fetch_add(1);
    TimerItem it;
    it.t = rt_t0 + tick_time(n.tick_offset, n.tick_hz, 0);
    it.kind = TimerItem::kTick;
    it.node = n.index;
    it.k = 0;
    (void)rt_timer_push(std::move(it));
  }
  for (std::uint32_t e = 0; e < executors.size(); ++e) {
    Executor& ex = *executors[e];
    for (int t = 0; t < ex.threads; ++t) ex.workers.emplace_back([this, e] { rt_worker(e); });
  }
  timer_thread = std::thread([this] { rt_timer(); });

  decltype(prestart_pushes) pending;
  {
    std::lock_guard<std::mutex> lk(inbox_m);
    rt_threads_running = true;  // push() from now on delivers directly
    pending.swap(prestart_pushes);
  }
  for (auto& p : pending) rt_deliver(*nodes[p.first], p.second.first, std::move(p.second.second), true);
}

void Runtime::rt_worker(std::uint32_t executor) {
  tl = ThreadState{this, static_cast<int>(executor), 0};
  Executor& ex = *executors[executor];
  for (;;) {
    std::uint32_t node;
    {
      std::unique_lock<std::mutex> lk(ex.m);
      ex.cv.wait(lk, [&] { return ex.stop || !ex.q.empty(); });
      if (ex.q.empty()) return;  // stop and drained
      node = ex.q.pop();
    }
    rt_exec_task(node);
  }
}

void Runtime::rt_post(NodeRt& n) {
  Executor& ex = *executors[n.executor];
  {
    std::lock_guard<std::mutex> lk(ex.m);
    ex.q.push(n.index);
  }
  ex.cv.notify_one();
}

void Runtime::rt_exec_task(std::uint32_t idx) {
  NodeRt& n = *nodes[idx];
  {
    std::lock_guard<std::mutex> lk(n.m);
    if (n.state != RtState::kScheduled) return;  // taken over by a blocked producer
    n.state = RtState::kRunning;
  }
  rt_run_node(n);
}

void Runtime::rt_run_node(NodeRt& n) {
  Context& c = *n.ctx;
  for (;;) {
    {
      std::unique_lock<std::mutex> lk(n.m);
      WorkItem item = halted.load(std::memory_order_relaxed) ? WorkItem{} : pick_work(n);
      if (item.kind == WorkItem::kNone) {
        n.state = RtState::kIdle;
        if (n.blocked_waiters) n.space_cv.notify_all();
        lk.unlock();
        rt_release();
        return;
      }
      prepare_inputs(n, item, steady_now());
      if (n.blocked_waiters) n.space_cv.notify_all();
    }
    Status st = n.instance->process(c);
    bool release_tick = false;
    {
      std::lock_guard<std::mutex> lk(n.m);
      (void)finish_process(n, st);
      if (c.eos_ && !n.ended) {
        n.ended = true;
        n.pending_tick = false;
        if (n.tick_hold) {
          n.tick_hold = false;
          release_tick = true;
        }
      }
    }
    c.release_inputs();
    for (std::size_t i = 0; i < c.out.size(); ++i) {
      OutItem& o = c.out[i];
      if (o.delay > 0) {
        active.fetch_add(1);
        TimerItem it;
        it.t = steady_now() + o.delay;
        it.kind = TimerItem::kDeliverOut;
        it.node = n.index;
        it.port = o.port;
        it.packet = std::move(o.packet);
        if (!rt_timer_push(std::move(it))) rt_release();  // stopping: a delayed emit is dropped
      } else {
        rt_publish(n, o.port, std::move(o.packet));
      }
    }
    c.out.clear();
    if (release_tick) rt_release();
  }
}

void Runtime::rt_publish(NodeRt& producer, std::uint32_t port, Packet&& pkt) {
  fan_out(producer, port, std::move(pkt), [this](NodeRt& c, std::uint32_t in, Packet&& p, bool may_trigger) {
    rt_deliver(c, in, std::move(p), may_trigger);
  });
}

void Runtime::rt_deliver(NodeRt& n, std::uint32_t port, Packet&& pkt, bool can_trigger) {
  InPort& p = n.inputs[port];
  for (auto& s : p.subscribers) s(pkt);
  const bool same_executor = tl.rt == this && tl.executor == static_cast<int>(n.executor);
  std::unique_lock<std::mutex> lk(n.m);
  if (p.kind == PortKind::kQueue && p.overflow == OverflowAction::kBlock) {
    while (p.ring.full()) {
      if (stopping.load() || halted.load()) {  // stop-aware: give up, count it
        ++p.received;
        ++p.dropped;
        return;
      }
      if (same_executor && n.state != RtState::kRunning && tl.depth < kMaxInlineDepth) {
        // The consumer is queued on our own executor (maybe behind us): run it here
        // rather than wait for a thread that may be this one.
        if (n.state == RtState::kIdle) active.fetch_add(1);
        n.state = RtState::kRunning;
        lk.unlock();
        ++tl.depth;
        rt_run_node(n);
        --tl.depth;
        lk.lock();
        continue;
      }
      if (tl.rt == this && tl.executor >= 0 && tl.depth < kMaxInlineDepth) {
        // Help our own executor while we wait: the task that frees this queue may be
        // queued behind us (a consumer further down on another executor may be waiting
        // for one of ours). Without this, two single-thread executors can deadlock.
        Executor& ex = *executors[static_cast<std::size_t>(tl.executor)];
        std::uint32_t task = 0;
        bool got = false;
        {
          std::lock_guard<std::mutex> el(ex.m);
          if (!ex.q.empty()) {
            task = ex.q.pop();
            got = true;
          }
        }
        if (got) {
          lk.unlock();
          ++tl.depth;
          rt_exec_task(task);
          --tl.depth;
          lk.lock();
          continue;
        }
      }
      ++n.blocked_waiters;
      n.space_cv.wait_for(lk, kBlockWaitSlice);
      --n.blocked_waiters;
    }
  }
  const bool trig = store_arrival(n, port, std::move(pkt)) && can_trigger;
  if (!trig || n.state != RtState::kIdle || halted.load(std::memory_order_relaxed)) return;
  const bool run_inline = same_executor && tl.depth < kMaxInlineDepth;
  n.state = run_inline ? RtState::kRunning : RtState::kScheduled;
  active.fetch_add(1);
  lk.unlock();
  if (run_inline) {
    ++tl.depth;
    rt_run_node(n);
    --tl.depth;
  } else {
    rt_post(n);
  }
}

void Runtime::rt_timer() {
  std::unique_lock<std::mutex> lk(timer_m);
  for (;;) {
    if (timer_stop) return;
    if (timer_heap.empty()) {
      timer_cv.wait(lk);
      continue;
    }
    const TimeNs t = timer_heap.front().t;
    if (t > steady_now()) {
      timer_cv.wait_until(lk, to_tp(t));
      continue;
    }
    std::pop_heap(timer_heap.begin(), timer_heap.end(), EventLater{});
    TimerItem it = std::move(timer_heap.back());
    timer_heap.pop_back();
    lk.unlock();
    NodeRt& n = *nodes[it.node];
    if (it.kind == TimerItem::kDeliverOut) {
      rt_publish(n, it.port, std::move(it.packet));
      rt_release();
      lk.lock();
      continue;
    }
    bool claim = false, again = false;
    {
      std::lock_guard<std::mutex> nl(n.m);
      if (!n.ended && !stopping.load()) {
        n.pending_tick = true;  // a source still busy with the last tick: newest tick wins
        n.pending_tick_k = it.k;
        again = true;
        if (n.state == RtState::kIdle) {
          n.state = RtState::kScheduled;
          active.fetch_add(1);
          claim = true;
        }
      }
    }
    if (claim) rt_post(n);
    lk.lock();
    if (again) {
      it.t = rt_t0 + tick_time(n.tick_offset, n.tick_hz, it.k + 1);
      it.k += 1;
      it.seq = ++timer_seq;
      timer_heap.push_back(std::move(it));
      std::push_heap(timer_heap.begin(), timer_heap.end(), EventLater{});
    }
  }
}

bool Runtime::rt_wait_until(std::optional<TimeNs> deadline) {
  // Returns true when the graph went quiet or a stop was requested, false at the deadline.
  std::unique_lock<std::mutex> lk(run_m);
  for (;;) {
    if (stop_requested.load() || active.load() == 0) return true;
    const TimeNs now = steady_now();
    if (deadline && now >= *deadline) return false;
    TimeNs wake = now + 100'000'000;  // re-check every 100 ms regardless
    if (progress_cb) {
      const auto since = std::chrono::steady_clock::now() - last_progress;
      const TimeNs due = static_cast<TimeNs>(progress_every * 1e9) -
                         std::chrono::duration_cast<std::chrono::nanoseconds>(since).count();
      if (due <= 0) {
        last_progress = std::chrono::steady_clock::now();
        Progress pr{now - rt_t0, spec.duration,
                    std::chrono::duration<double>(last_progress - wall_start).count()};
        lk.unlock();
        progress_cb(pr);
        lk.lock();
        continue;
      }
      wake = std::min(wake, now + due);
    }
    if (deadline) wake = std::min(wake, *deadline);
    run_cv.wait_until(lk, to_tp(wake));
  }
}

void Runtime::rt_shutdown() {
  if (!rt_threads_running) return;
  stopping.store(true);
  // 1. stop sources: no more ticks, pending delayed emits are discarded
  {
    std::lock_guard<std::mutex> lk(timer_m);
    timer_stop = true;
  }
  timer_cv.notify_all();
  if (timer_thread.joinable()) timer_thread.join();
  std::size_t discarded = 0;
  {
    std::lock_guard<std::mutex> lk(timer_m);
    for (auto& it : timer_heap)
      if (it.kind == TimerItem::kDeliverOut) ++discarded;
    timer_heap.clear();
  }
  for (std::size_t i = 0; i < discarded; ++i) rt_release();
  for (auto& np : nodes) {
    NodeRt& n = *np;
    bool rel = false;
    {
      std::lock_guard<std::mutex> lk(n.m);
      n.pending_tick = false;
      if (n.tick_hold) {
        n.tick_hold = false;
        rel = true;
      }
      n.space_cv.notify_all();  // blocked producers notice `stopping`
    }
    if (rel) rt_release();
  }
  // 2. drain: queued and in-flight runs finish (no new ticks)
  {
    std::unique_lock<std::mutex> lk(run_m);
    while (active.load() > 0) run_cv.wait_for(lk, std::chrono::milliseconds(50));
  }
  // 3. join threads
  for (auto& ex : executors) {
    {
      std::lock_guard<std::mutex> lk(ex->m);
      ex->stop = true;
    }
    ex->cv.notify_all();
  }
  for (auto& ex : executors)
    for (auto& t : ex->workers)
      if (t.joinable()) t.join();
  for (auto& ex : executors) ex->workers.clear();
  std::lock_guard<std::mutex> lk(inbox_m);
  rt_threads_running = false;
}

}  // namespace mcdt::engine_detail
