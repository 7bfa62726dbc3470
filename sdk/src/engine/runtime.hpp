#pragma once
// Private runtime of mcdt::Engine. Not installed; see docs/architecture.md ("Engine").
//
// A Runtime is built once from a validated spec: the immutable Graph, the nodes' state
// (Dataflow) and one Scheduler, deterministic or realtime. It owns the lifecycle (open in
// graph order, run, shutdown, close) and the public API's lookups and summaries.

#include <memory>
#include <string>

#include "engine/dataflow.hpp"
#include "engine/graph.hpp"
#include "engine/scheduler.hpp"
#include "mcdt/engine.hpp"

namespace mcdt::engine_detail {

class Runtime {
 public:
  /// `spec` must have passed validate_pipeline() against `registry`.
  static Result<std::unique_ptr<Runtime>> build(PipelineSpec spec, std::shared_ptr<PluginRegistry> registry);
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  Status start();
  Status push(const std::string& node_port, Packet packet);
  Status subscribe(const std::string& node_port, Engine::Subscriber cb);
  Status step();
  Status run_until(TimeNs t);
  RunSummary run();
  void stop() { status_.request_stop(); }
  void set_progress(std::function<void(const Progress&)> cb, double every);
  TimeNs now() const { return finished_ ? end_time_ : scheduler_->now(); }
  RunSummary summary() const;
  const PipelineSpec& spec() const { return spec_; }
  bool realtime() const { return spec_.mode == SchedulerMode::kRealtime; }

 private:
  Runtime(PipelineSpec spec, std::shared_ptr<PluginRegistry> registry);
  void finish();  ///< end of run(): stop the scheduler, close the nodes
  void close_nodes();
  double wall_elapsed() const;

  // Declared first: destroyed last, after every node and packet (libraries unload last).
  std::shared_ptr<PluginRegistry> registry_;
  PipelineSpec spec_;
  Graph graph_;
  RunStatus status_;
  ProgressReporter progress_;
  Dataflow flow_;
  std::unique_ptr<Scheduler> scheduler_;
  bool started_ = false, finished_ = false;
  Status start_status_;
  double wall_seconds_ = 0.0;
  TimeNs end_time_ = 0;
};

}  // namespace mcdt::engine_detail
