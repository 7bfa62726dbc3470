#pragma once
/// \file
/// PipelineSpec: a flat graph, as read. Produced by the YAML reader (config.hpp) from a
/// pipeline file, or from a fleet file whose robots' pipelines are expanded with
/// qualified names ("mav1/detector"); apps may also build one in code. validate_pipeline()
/// checks it and gives the ValidatedPipeline that the engine runs.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mcdt/diagnostics.hpp"
#include "mcdt/params.hpp"
#include "mcdt/stamp.hpp"

namespace mcdt {

/// How an input port buffers packets and whether arrivals run the node.
enum class InputPolicy {
  /// Arrival runs the node. One slot, newest wins: packets arriving while the node is
  /// busy replace the waiting one and are counted as dropped (the paper's "skip frames
  /// while the detector is busy"). Same as queue(1, drop_oldest). Default for the first
  /// input.
  kTrigger,
  /// Does not run the node. One slot, newest wins; the node reads it when another port
  /// triggers it. Unread packets that are overwritten are counted as dropped. Default
  /// for every other input.
  kLatest,
  /// Arrival runs the node; a bounded FIFO of `queue_size`, each packet gets its own run
  /// in order. When full: drop_oldest (counted) or block (the producer waits; in
  /// deterministic mode the packet waits in the producer's output, nothing is lost).
  kQueue,
  /// Arrival runs the node once every port of the node's sync group holds a packet and
  /// their capture times are within `sync_tolerance`; unmatched older packets are
  /// dropped and counted.
  kSync,
};
const char* to_string(InputPolicy p);

enum class OverflowAction { kDropOldest, kBlock };

/// Which packets of a binding reach the port, by the packet's stamp.robot_id compared
/// with the consuming node's robot_id: lets one world node serve N robots.
enum class RobotFilter { kAll, kOwn, kOthers };

/// What happens when a node's process() fails (returns an error or throws).
enum class ErrorPolicy {
  kStop,      ///< the run stops with the node's status (default)
  kContinue,  ///< the error is recorded and counted; the node and the others keep running
};

/// One edge into an input port. Several bindings may feed the same port (fan-in); the
/// port's policy is that of its first binding.
struct InputBinding {
  std::string port;       ///< input port on this node
  std::string from_node;  ///< producer (qualified name); empty when external
  std::string from_port;  ///< producer's output port
  bool external = false;  ///< fed by the embedding app through Engine::push()
  InputPolicy policy = InputPolicy::kLatest;
  std::size_t queue_size = 1;
  OverflowAction overflow = OverflowAction::kDropOldest;
  TimeNs sync_tolerance = 0;
  /// A feedback edge may close a cycle (tracker -> ROI policy -> detector). With policy
  /// latest (the default) it never triggers, and packets older than max_staleness (by
  /// capture time) are not delivered. With policy queue every packet is kept and
  /// triggers the node (a loop whose every message counts, such as the commands of N
  /// robots back to the simulated world).
  bool feedback = false;
  std::optional<TimeNs> max_staleness;
  RobotFilter accept = RobotFilter::kAll;
  SourceMark mark;
};

/// Where a parameter is written: errors about its name point at the key, errors about
/// its value at the value.
struct ParamMark {
  SourceMark key;
  SourceMark value;
};

/// Where the parts of a node are written, so that errors point at the exact place; empty
/// for specs built in code (errors then point at the node, or name it only).
struct NodeMarks {
  SourceMark plugin;                        ///< the `plugin:` value
  SourceMark executor;                      ///< the `executor:` value
  std::map<std::string, ParamMark> params;  ///< parameter name -> its key and value
};

struct NodeSpec {
  std::string name;   ///< unique, qualified ("mav1/detector") in fleets
  std::string type;   ///< node type registered by a plugin ("sim_ssd")
  Params params;      ///< validated, defaults filled in
  std::string executor = "default";
  std::uint32_t robot_id = 0;
  /// Simulated time one process() takes in deterministic mode (the detector's 257 ms).
  TimeNs service_time = 0;
  /// Clock-driven nodes (sources): process() is called at this rate with is_tick().
  double tick_hz = 0.0;
  TimeNs tick_offset = 0;  ///< first tick time
  std::optional<ErrorPolicy> on_error;  ///< overrides the pipeline's policy
  std::vector<InputBinding> inputs;
  SourceMark mark;   ///< the node's map
  NodeMarks marks;   ///< its parts
};

struct ExecutorSpec {
  std::string name;
  int threads = 1;
  SourceMark mark;
};

enum class SchedulerMode { kDeterministic, kRealtime };
const char* to_string(SchedulerMode m);

struct PipelineSpec {
  std::string name;
  std::string file;  ///< where it came from ("<string>" for in-memory YAML)
  SchedulerMode mode = SchedulerMode::kDeterministic;
  std::uint64_t seed = 0;
  std::optional<TimeNs> duration;  ///< run length; none: until every source ended
  ErrorPolicy on_error = ErrorPolicy::kStop;
  std::vector<ExecutorSpec> executors;  ///< "default" is always present
  std::vector<NodeSpec> nodes;

  const NodeSpec* find_node(const std::string& name) const;
};

}  // namespace mcdt
