#pragma once
/// \file
/// Engine: runs a pipeline, in deterministic (simulated clock) or realtime mode.
///
/// \code
///   auto engine = mcdt::Engine::from_file("pipelines/demo.yaml");
///   if (!engine) { std::cerr << engine.status().message(); return 1; }
///   (*engine)->subscribe("printer.in", [](const mcdt::Packet& p) { ... });   // an input or output "node.port"
///   (*engine)->push("gain.in", mcdt::make_packet(mcdt::Scalar{1.0}, {}));    // an `external: true` input
///   auto summary = (*engine)->run();
/// \endcode
///
/// Deterministic mode: one thread, a discrete-event queue ordered by (time, insertion
/// order). Nodes with a service time are busy for that simulated time and publish when
/// it has passed. The same YAML and seed give bit-identical outputs on any machine.
///
/// Realtime mode: named executors (thread pools); a node never runs concurrently with
/// itself; an idle downstream node on the same executor runs inline on the producer's
/// thread (no hand-off), others are posted to their executor.
///
/// Shutdown (destructor or stop()): stop sources, drain queued work, join threads, close
/// and destroy nodes, then release the plugin libraries.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mcdt/config.hpp"
#include "mcdt/diagnostics.hpp"
#include "mcdt/packet.hpp"
#include "mcdt/pipeline_spec.hpp"
#include "mcdt/plugin_host.hpp"
#include "mcdt/status.hpp"

namespace mcdt {

struct EngineOptions {
  std::optional<SchedulerMode> mode;  ///< overrides the file
  std::optional<std::uint64_t> seed;  ///< overrides the file
  std::optional<TimeNs> duration;     ///< overrides the file
  bool load_default_plugins = true;   ///< $MCDT_PLUGIN_PATH and the SDK's plugin dir
  std::vector<std::string> plugin_dirs;  ///< loaded in addition
};

struct PortStats {
  std::string port;
  std::uint64_t received = 0;  ///< packets that reached the port
  std::uint64_t dropped = 0;   ///< overwritten or evicted before the node read them
  std::uint64_t stale = 0;     ///< feedback packets withheld as older than max_staleness
};

/// How often a node gave one did_not_run() reason.
struct ReasonCount {
  std::string reason;
  std::uint64_t count = 0;
};

struct NodeStats {
  std::string name;
  std::string type;
  std::uint64_t runs = 0;         ///< process() calls that ran
  std::uint64_t did_not_run = 0;  ///< calls that said "did not run on this frame"
  std::uint64_t errors = 0;
  std::uint64_t emitted = 0;
  std::vector<PortStats> inputs;
  /// The most frequent did_not_run() reasons (at most kTopReasons), most frequent first;
  /// their counts sum to did_not_run when the node gave few distinct reasons. Beyond 16
  /// distinct texts, new ones are counted together as "(other reasons)".
  std::vector<ReasonCount> did_not_run_reasons;
  static constexpr std::size_t kTopReasons = 5;
};

/// A failure of one node's process(), with the stamp it was processing.
struct NodeError {
  std::string node;
  std::string type;
  Stamp stamp;
  Status status;
  std::string str() const;  ///< "node 'det' (sim_ssd) at t=1.250 s seq 50 robot 1: ..."
};

struct RunSummary {
  Status status;                 ///< OK, or why the run stopped
  TimeNs end_time = 0;           ///< engine clock at the end
  double wall_seconds = 0.0;
  std::vector<NodeStats> nodes;
  std::vector<NodeError> errors;
  const NodeStats* node(const std::string& name) const;
};

struct Progress {
  TimeNs now = 0;
  std::optional<TimeNs> duration;
  double wall_seconds = 0.0;
};

class Engine {
 public:
  using Subscriber = std::function<void(const Packet&)>;

  static Result<std::unique_ptr<Engine>> from_file(const std::string& path, EngineOptions options = {});
  static Result<std::unique_ptr<Engine>> from_string(const std::string& yaml, EngineOptions options = {});
  /// Runs a validated pipeline (config.hpp) with nodes from `registry`, the registry it
  /// was validated against (shared: it must outlive the nodes). Not checked again.
  static Result<std::unique_ptr<Engine>> from_spec(ValidatedPipeline pipeline,
                                                   std::shared_ptr<PluginRegistry> registry,
                                                   EngineOptions options = {});
  /// A spec built in code: validate_pipeline(), then the above.
  static Result<std::unique_ptr<Engine>> from_spec(PipelineSpec spec,
                                                   std::shared_ptr<PluginRegistry> registry,
                                                   EngineOptions options = {});

  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Opens every node (in graph order). Called by run()/step() if not called before.
  Status start();

  /// Delivers a packet to an `external: true` input "node.port" at the engine's current
  /// time (deterministic) or now (realtime).
  Status push(const std::string& node_port, Packet packet);

  /// Calls `callback` for every packet emitted on output "node.port" (on the producing
  /// thread in realtime mode). Subscribe before start().
  Status subscribe(const std::string& node_port, Subscriber callback);

  /// Deterministic mode: processes every event at the next event time. Returns
  /// OutOfRange when nothing is left to do.
  Status step();

  /// Deterministic: processes events up to and including simulated time `t`.
  /// Realtime: runs until the steady clock passes `t` (relative to start()).
  Status run_until(TimeNs t);

  /// Runs to the configured duration, or until every source ended and work drained.
  RunSummary run();

  /// Asks a running engine to stop (thread-safe); run() returns soon after.
  void stop();

  /// Called from run() about every `every_wall_seconds` of wall time.
  void set_progress_callback(std::function<void(const Progress&)> cb, double every_wall_seconds = 0.5);

  TimeNs now() const;
  SchedulerMode mode() const;
  const PipelineSpec& spec() const;
  RunSummary summary() const;

 private:
  struct Impl;
  explicit Engine(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcdt
