// Realtime scheduler: named executors (thread pools), a timer thread for source ticks and
// delayed emits, steady clock.
//
// Each node has a run state under its mutex: idle, scheduled (a task for it is in its
// executor's queue) or running (one thread owns it). Only the owner calls process(), so a
// node never runs concurrently with itself; packets that arrive meanwhile go into its
// ports by policy, and the owner loops until no triggering work is left. A producer that
// finds an idle consumer on its own executor runs it inline (bounded depth) instead of
// posting it, so a hop costs a mutex and a virtual call, not a thread hand-off.
//
// `active_` counts outstanding work: claimed nodes, pending delayed emits and ticking
// sources that have not ended. A claim is taken before the claimer's own unit is
// released, so `active_` reaches zero only when the graph is quiet.

#include "engine/realtime.hpp"

#include <algorithm>

namespace mcdt::engine_detail {

namespace {
constexpr int kMaxInlineDepth = 32;
constexpr auto kBlockWaitSlice = std::chrono::milliseconds(2);

struct ThreadState {
  const RealtimeScheduler* scheduler = nullptr;
  int executor = -1;
  int depth = 0;
};
thread_local ThreadState tl;

std::chrono::steady_clock::time_point to_tp(TimeNs t) {
  return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(t));
}
}  // namespace

RealtimeScheduler::RealtimeScheduler(Dataflow& flow, ProgressReporter& progress, std::optional<TimeNs> duration)
    : flow_(flow), status_(flow.status()), progress_(progress), duration_(duration), rt_(flow.size()) {
  for (const ExecutorDef& d : flow.graph().executors()) {
    auto ex = std::make_unique<Executor>();
    ex->name = d.name;
    ex->threads = d.threads;
    executors_.push_back(std::move(ex));
  }
}

void RealtimeScheduler::release() {
  if (active_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
    std::lock_guard<std::mutex> lk(status_.wake_m);
    status_.wake.notify_all();
  }
}

bool RealtimeScheduler::timer_push(Event&& item) {
  bool front;
  {
    std::lock_guard<std::mutex> lk(timer_m_);
    if (timer_stop_) return false;  // shutting down: the caller drops it
    item.seq = ++timer_seq_;
    timer_heap_.push_back(std::move(item));
    std::push_heap(timer_heap_.begin(), timer_heap_.end(), EventLater{});
    front = timer_heap_.front().seq == timer_seq_;
  }
  if (front) timer_cv_.notify_one();
  return true;
}

void RealtimeScheduler::start() {
  t0_ = steady_now();
  timer_heap_.reserve(16 + flow_.size());
  for (std::uint32_t i = 0; i < flow_.size(); ++i) {
    const NodeDef& d = flow_.node(i).def;
    if (!d.ticking()) continue;
    rt_[i].tick_hold = true;
    active_.fetch_add(1);
    Event it;
    it.t = t0_ + tick_time(d.tick_offset, d.tick_hz, 0);
    it.kind = Event::kTick;
    it.node = i;
    it.k = 0;
    (void)timer_push(std::move(it));
  }
  for (std::uint32_t e = 0; e < executors_.size(); ++e) {
    Executor& ex = *executors_[e];
    for (int t = 0; t < ex.threads; ++t) ex.workers.emplace_back([this, e] { worker(e); });
  }
  timer_thread_ = std::thread([this] { timer(); });

  std::vector<PendingPush> pending;
  {
    std::lock_guard<std::mutex> lk(push_m_);
    threads_running_ = true;  // push() from now on delivers directly
    pending.swap(prestart_);
  }
  for (auto& p : pending) deliver(flow_.node(p.node), p.port, std::move(p.packet), true);
}

Status RealtimeScheduler::push(NodeState& n, std::uint32_t port, Packet packet, const std::string& where) {
  {
    std::lock_guard<std::mutex> lk(push_m_);
    if (stopping_.load()) return FailedPrecondition("push('" + where + "'): the engine is stopping");
    if (!threads_running_) {
      prestart_.push_back(PendingPush{n.def.index, port, std::move(packet)});
      return OkStatus();
    }
  }
  deliver(n, port, std::move(packet), true);
  return OkStatus();
}

void RealtimeScheduler::worker(std::uint32_t executor) {
  tl = ThreadState{this, static_cast<int>(executor), 0};
  Executor& ex = *executors_[executor];
  for (;;) {
    std::uint32_t node;
    {
      std::unique_lock<std::mutex> lk(ex.m);
      ex.cv.wait(lk, [&] { return ex.stop || !ex.q.empty(); });
      if (ex.q.empty()) return;  // stop and drained
      node = ex.q.pop();
    }
    exec_task(node);
  }
}

void RealtimeScheduler::post(NodeState& n) {
  Executor& ex = *executors_[n.def.executor];
  {
    std::lock_guard<std::mutex> lk(ex.m);
    ex.q.push(n.def.index);
  }
  ex.cv.notify_one();
}

void RealtimeScheduler::exec_task(std::uint32_t idx) {
  RtNode& r = rt_[idx];
  {
    std::lock_guard<std::mutex> lk(r.m);
    if (r.state != RunState::kScheduled) return;  // taken over by a blocked producer
    r.state = RunState::kRunning;
  }
  run_node(flow_.node(idx));
}

void RealtimeScheduler::run_node(NodeState& n) {
  RtNode& r = rt_[n.def.index];
  Context& c = *n.ctx;
  for (;;) {
    {
      std::unique_lock<std::mutex> lk(r.m);
      WorkItem item = status_.halted() ? WorkItem{} : flow_.pick_work(n, !stopping_.load(std::memory_order_relaxed));
      if (item.kind == WorkItem::kNone) {
        r.state = RunState::kIdle;
        if (r.blocked_waiters) r.space_cv.notify_all();
        lk.unlock();
        release();
        return;
      }
      flow_.prepare_inputs(n, item, steady_now());
      if (r.blocked_waiters) r.space_cv.notify_all();
    }
    Status st = n.instance->process(c);
    const bool release_tick = finish_run(n, r, st);
    c.release_inputs();
    dispatch_outputs(n);
    if (release_tick) release();
  }
}

// Counts the run; returns whether the source just ended (its tick unit is released).
bool RealtimeScheduler::finish_run(NodeState& n, RtNode& r, const Status& st) {
  std::lock_guard<std::mutex> lk(r.m);
  (void)flow_.finish_process(n, st);
  if (!n.ctx->ended_stream() || n.ended) return false;
  n.ended = true;
  n.pending_tick = false;
  if (!r.tick_hold) return false;
  r.tick_hold = false;
  return true;
}

void RealtimeScheduler::dispatch_outputs(NodeState& n) {
  Context& c = *n.ctx;
  for (std::size_t i = 0; i < c.out.size(); ++i) {
    OutItem& o = c.out[i];
    if (o.delay > 0) {
      active_.fetch_add(1);
      Event it;
      it.t = steady_now() + o.delay;
      it.kind = Event::kDeliverOut;
      it.node = n.def.index;
      it.port = o.port;
      it.packet = std::move(o.packet);
      if (!timer_push(std::move(it))) release();  // stopping: a delayed emit is dropped
    } else {
      publish(n, o.port, std::move(o.packet));
    }
  }
  c.out.clear();
}

void RealtimeScheduler::publish(NodeState& producer, std::uint32_t port, Packet&& pkt) {
  flow_.fan_out(producer, port, std::move(pkt), [this](NodeState& c, std::uint32_t in, Packet&& p, bool may_trigger) {
    deliver(c, in, std::move(p), may_trigger);
  });
}

void RealtimeScheduler::deliver(NodeState& n, std::uint32_t port, Packet&& pkt, bool can_trigger) {
  const InputDef& d = n.def.inputs[port];
  RtNode& r = rt_[n.def.index];
  for (auto& s : n.inputs[port].subscribers) s(pkt);
  const bool same_executor = tl.scheduler == this && tl.executor == static_cast<int>(n.def.executor);
  std::unique_lock<std::mutex> lk(r.m);
  if (d.kind == PortKind::kQueue && d.overflow == OverflowAction::kBlock && !wait_for_space(n, port, lk)) return;
  const bool trig = flow_.store_arrival(n, port, std::move(pkt)) && can_trigger;
  if (!trig || r.state != RunState::kIdle || status_.halted()) return;
  const bool run_inline = same_executor && tl.depth < kMaxInlineDepth;
  r.state = run_inline ? RunState::kRunning : RunState::kScheduled;
  active_.fetch_add(1);
  lk.unlock();
  if (run_inline) {
    ++tl.depth;
    run_node(n);
    --tl.depth;
  } else {
    post(n);
  }
}

bool RealtimeScheduler::wait_for_space(NodeState& n, std::uint32_t port, std::unique_lock<std::mutex>& lk) {
  RtNode& r = rt_[n.def.index];
  InputState& p = n.inputs[port];
  const bool same_executor = tl.scheduler == this && tl.executor == static_cast<int>(n.def.executor);
  while (p.ring.full()) {
    if (stopping_.load() || status_.halted()) {  // stop-aware: give up, count it
      ++p.received;
      ++p.dropped;
      return false;
    }
    if (same_executor && r.state != RunState::kRunning && tl.depth < kMaxInlineDepth) {
      // The consumer is queued on our own executor (maybe behind us): run it here
      // rather than wait for a thread that may be this one.
      if (r.state == RunState::kIdle) active_.fetch_add(1);
      r.state = RunState::kRunning;
      lk.unlock();
      ++tl.depth;
      run_node(n);
      --tl.depth;
      lk.lock();
      continue;
    }
    if (tl.scheduler == this && tl.executor >= 0 && tl.depth < kMaxInlineDepth) {
      // Help our own executor while we wait: the task that frees this queue may be
      // queued behind us (a consumer further down on another executor may be waiting
      // for one of ours). Without this, two single-thread executors can deadlock.
      Executor& ex = *executors_[static_cast<std::size_t>(tl.executor)];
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
        exec_task(task);
        --tl.depth;
        lk.lock();
        continue;
      }
    }
    ++r.blocked_waiters;
    r.space_cv.wait_for(lk, kBlockWaitSlice);
    --r.blocked_waiters;
  }
  return true;
}

void RealtimeScheduler::timer() {
  std::unique_lock<std::mutex> lk(timer_m_);
  for (;;) {
    if (timer_stop_) return;
    if (timer_heap_.empty()) {
      timer_cv_.wait(lk);
      continue;
    }
    const TimeNs t = timer_heap_.front().t;
    if (t > steady_now()) {
      timer_cv_.wait_until(lk, to_tp(t));
      continue;
    }
    std::pop_heap(timer_heap_.begin(), timer_heap_.end(), EventLater{});
    Event it = std::move(timer_heap_.back());
    timer_heap_.pop_back();
    lk.unlock();
    if (it.kind == Event::kDeliverOut) {
      publish(flow_.node(it.node), it.port, std::move(it.packet));
      release();
    } else {
      fire_tick(std::move(it));
    }
    lk.lock();
  }
}

// A tick of a source: claims it when idle, and schedules the next tick (timer_m_ is not
// held on entry).
void RealtimeScheduler::fire_tick(Event&& it) {
  NodeState& n = flow_.node(it.node);
  RtNode& r = rt_[it.node];
  bool claim = false, again = false;
  {
    std::lock_guard<std::mutex> nl(r.m);
    if (!n.ended && !stopping_.load()) {
      n.pending_tick = true;  // a source still busy with the last tick: newest tick wins
      n.pending_tick_k = it.k;
      again = true;
      if (r.state == RunState::kIdle) {
        r.state = RunState::kScheduled;
        active_.fetch_add(1);
        claim = true;
      }
    }
  }
  if (claim) post(n);
  if (!again) return;
  std::lock_guard<std::mutex> lk(timer_m_);
  it.t = t0_ + tick_time(n.def.tick_offset, n.def.tick_hz, it.k + 1);
  it.k += 1;
  it.seq = ++timer_seq_;
  timer_heap_.push_back(std::move(it));
  std::push_heap(timer_heap_.begin(), timer_heap_.end(), EventLater{});
}

void RealtimeScheduler::run_until(TimeNs t) {
  const TimeNs deadline = t0_ + t;
  while (!status_.stop_requested() && steady_now() < deadline) {
    std::unique_lock<std::mutex> lk(status_.wake_m);
    status_.wake.wait_until(lk, to_tp(std::min(deadline, steady_now() + 100'000'000)));
  }
}

void RealtimeScheduler::run(std::optional<TimeNs> duration) {
  std::optional<TimeNs> deadline;
  if (duration) deadline = t0_ + *duration;
  (void)wait_until(deadline);
}

bool RealtimeScheduler::wait_until(std::optional<TimeNs> deadline) {
  std::unique_lock<std::mutex> lk(status_.wake_m);
  for (;;) {
    if (status_.stop_requested() || active_.load() == 0) return true;
    const TimeNs now = steady_now();
    if (deadline && now >= *deadline) return false;
    TimeNs wake = now + 100'000'000;  // re-check every 100 ms regardless
    if (progress_.callback) {
      const auto since = std::chrono::steady_clock::now() - progress_.last;
      const TimeNs due = static_cast<TimeNs>(progress_.every * 1e9) -
                         std::chrono::duration_cast<std::chrono::nanoseconds>(since).count();
      if (due <= 0) {
        report_progress(lk, now);
        continue;
      }
      wake = std::min(wake, now + due);
    }
    if (deadline) wake = std::min(wake, *deadline);
    status_.wake.wait_until(lk, to_tp(wake));
  }
}

void RealtimeScheduler::report_progress(std::unique_lock<std::mutex>& lk, TimeNs now) {
  progress_.last = std::chrono::steady_clock::now();
  Progress pr{now - t0_, duration_, progress_.elapsed(progress_.last)};
  lk.unlock();
  progress_.callback(pr);
  lk.lock();
}

// 1. stop sources: no more ticks, pending delayed emits are discarded.
void RealtimeScheduler::stop_timer() {
  {
    std::lock_guard<std::mutex> lk(timer_m_);
    timer_stop_ = true;
  }
  timer_cv_.notify_all();
  if (timer_thread_.joinable()) timer_thread_.join();
  std::size_t discarded = 0;
  {
    std::lock_guard<std::mutex> lk(timer_m_);
    for (auto& it : timer_heap_)
      if (it.kind == Event::kDeliverOut) ++discarded;
    timer_heap_.clear();
  }
  for (std::size_t i = 0; i < discarded; ++i) release();
  for (std::uint32_t i = 0; i < flow_.size(); ++i) {
    RtNode& r = rt_[i];
    bool rel = false;
    {
      std::lock_guard<std::mutex> lk(r.m);
      flow_.node(i).pending_tick = false;
      if (r.tick_hold) {
        r.tick_hold = false;
        rel = true;
      }
      r.space_cv.notify_all();  // blocked producers notice `stopping_`
    }
    if (rel) release();
  }
}

// 2. drain: queued and in-flight runs finish (no new ticks); 3. join the threads.
void RealtimeScheduler::drain_and_join() {
  {
    std::unique_lock<std::mutex> lk(status_.wake_m);
    while (active_.load() > 0) status_.wake.wait_for(lk, std::chrono::milliseconds(50));
  }
  for (auto& ex : executors_) {
    {
      std::lock_guard<std::mutex> lk(ex->m);
      ex->stop = true;
    }
    ex->cv.notify_all();
  }
  for (auto& ex : executors_)
    for (auto& t : ex->workers)
      if (t.joinable()) t.join();
  for (auto& ex : executors_) ex->workers.clear();
}

void RealtimeScheduler::shutdown() {
  {
    std::lock_guard<std::mutex> lk(push_m_);
    if (!threads_running_) return;
  }
  stopping_.store(true);
  stop_timer();
  drain_and_join();
  std::lock_guard<std::mutex> lk(push_m_);
  threads_running_ = false;
}

void RealtimeScheduler::release_packets() {
  {
    std::lock_guard<std::mutex> lk(timer_m_);
    timer_heap_.clear();
  }
  std::lock_guard<std::mutex> lk(push_m_);
  prestart_.clear();
}

std::unique_ptr<Scheduler> make_realtime_scheduler(Dataflow& flow, ProgressReporter& progress,
                                                   std::optional<TimeNs> duration) {
  return std::make_unique<RealtimeScheduler>(flow, progress, duration);
}

}  // namespace mcdt::engine_detail
