#pragma once
// Realtime scheduler: named executors (thread pools), a timer thread for source ticks and
// delayed emits, steady clock. See realtime.cpp for the run-state protocol.

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/scheduler.hpp"

namespace mcdt::engine_detail {

enum class RunState : std::uint8_t { kIdle, kScheduled, kRunning };

/// This scheduler's state of one node; `m` also guards the node's NodeState. One cache
/// line each: neighbouring nodes' mutexes are taken by different threads.
struct alignas(64) RtNode {
  std::mutex m;
  std::condition_variable space_cv;  ///< a full block queue got space
  RunState state = RunState::kIdle;
  int blocked_waiters = 0;
  bool tick_hold = false;  ///< holds one unit of `active_` until the source ends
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

class RealtimeScheduler final : public Scheduler {
 public:
  RealtimeScheduler(Dataflow& flow, ProgressReporter& progress, std::optional<TimeNs> duration);
  ~RealtimeScheduler() override { shutdown(); }

  void start() override;
  Status push(NodeState& n, std::uint32_t port, Packet packet, const std::string& where) override;
  Status step() override { return FailedPrecondition("step() is for deterministic mode; use run() or run_until()"); }
  void run_until(TimeNs t) override;
  void run(std::optional<TimeNs> duration) override;
  TimeNs finish() override {
    shutdown();
    return steady_now();
  }
  TimeNs now() const override { return steady_now(); }
  std::unique_lock<std::mutex> lock_node(std::uint32_t i) override { return std::unique_lock<std::mutex>(rt_[i].m); }
  bool may_subscribe(bool started) const override { return !started; }
  void release_packets() override;

 private:
  void shutdown();
  void stop_timer();
  void drain_and_join();
  void worker(std::uint32_t executor);
  void timer();
  void fire_tick(Event&& it);
  void exec_task(std::uint32_t node);
  void run_node(NodeState& n);
  bool finish_run(NodeState& n, RtNode& r, const Status& st);
  void dispatch_outputs(NodeState& n);
  void publish(NodeState& producer, std::uint32_t port, Packet&& pkt);
  void deliver(NodeState& n, std::uint32_t port, Packet&& pkt, bool can_trigger);
  /// Waits, helping where it can, until the full block queue `port` of `n` has room;
  /// false when the run stops first (the packet is then dropped and counted).
  bool wait_for_space(NodeState& n, std::uint32_t port, std::unique_lock<std::mutex>& lk);
  void post(NodeState& n);
  bool timer_push(Event&& item);  ///< false once the timer stopped
  void release();                 ///< one unit of outstanding work done
  /// True when the graph went quiet or a stop was requested, false at the deadline.
  bool wait_until(std::optional<TimeNs> deadline);
  void report_progress(std::unique_lock<std::mutex>& lk, TimeNs now);

  Dataflow& flow_;
  RunStatus& status_;
  ProgressReporter& progress_;
  const std::optional<TimeNs> duration_;
  std::vector<RtNode> rt_;
  std::vector<std::unique_ptr<Executor>> executors_;
  TimeNs t0_ = 0;  ///< steady time of start()
  /// Outstanding work: claimed nodes, pending delayed emits, ticking sources that have not
  /// ended. Zero only when the graph is quiet.
  alignas(64) std::atomic<std::int64_t> active_{0};
  alignas(64) std::atomic<bool> stopping_{false};
  std::mutex timer_m_;
  std::condition_variable timer_cv_;
  std::vector<Event> timer_heap_;
  std::uint64_t timer_seq_ = 0;
  bool timer_stop_ = false;
  std::thread timer_thread_;
  std::mutex push_m_;  ///< guards threads_running_ and prestart_ against push()
  bool threads_running_ = false;
  struct PendingPush {
    std::uint32_t node, port;
    Packet packet;
  };
  std::vector<PendingPush> prestart_;
};

}  // namespace mcdt::engine_detail
