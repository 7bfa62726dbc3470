#pragma once
// The scheduler interface: when and on which thread each node runs. Two
// implementations, each owning its own per-node state:
//  - DeterministicScheduler (deterministic.cpp): one thread, a discrete-event queue on
//    a simulated clock; a busy flag and the packets of blocked producers per node.
//  - RealtimeScheduler (realtime.cpp): executors (thread pools), a timer thread, the
//    steady clock; a mutex, a run state and blocked-producer waits per node.
// Both move packets only through the Dataflow's port policies, so a policy behaves the
// same in both modes.

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "engine/dataflow.hpp"

namespace mcdt::engine_detail {

struct ProgressReporter;

class Scheduler {
 public:
  virtual ~Scheduler() = default;

  /// Every node is open: schedules the first ticks (and starts the threads).
  virtual void start() = 0;
  /// Delivers `packet` to external input `port` of `n` (Engine::push; checked).
  /// `where` is "node.port" for messages.
  virtual Status push(NodeState& n, std::uint32_t port, Packet packet, const std::string& where) = 0;
  /// Deterministic: every event at the next event time. Realtime: FailedPrecondition.
  virtual Status step() = 0;
  /// Runs up to engine time `t`.
  virtual void run_until(TimeNs t) = 0;
  /// Runs to `duration`, or until the graph is quiet (every source ended, work drained).
  virtual void run(std::optional<TimeNs> duration) = 0;
  /// Ends the run (joins any threads) and returns the engine time at its end.
  virtual TimeNs finish() = 0;
  /// Deterministic: the simulated time. Realtime: the steady clock.
  virtual TimeNs now() const = 0;
  /// Holds node `i`'s state still while it is read from another thread.
  virtual std::unique_lock<std::mutex> lock_node(std::uint32_t i) = 0;
  /// Whether subscribe() may still add a subscriber.
  virtual bool may_subscribe(bool started) const = 0;
  /// Releases every packet the scheduler holds (queued events, blocked producers).
  virtual void release_packets() = 0;
};

std::unique_ptr<Scheduler> make_deterministic_scheduler(Dataflow& flow, ProgressReporter& progress,
                                                        std::optional<TimeNs> duration);
std::unique_ptr<Scheduler> make_realtime_scheduler(Dataflow& flow, ProgressReporter& progress,
                                                   std::optional<TimeNs> duration);

}  // namespace mcdt::engine_detail
