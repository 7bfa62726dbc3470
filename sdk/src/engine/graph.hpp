#pragma once
// The immutable graph of a run: every node's ports, policies and edges resolved to
// indices, the executors and the graph order. Built once from a validated spec and never
// changed afterwards; both schedulers read it, neither writes it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/support.hpp"
#include "mcdt/pipeline_spec.hpp"
#include "mcdt/plugin_host.hpp"

namespace mcdt::engine_detail {

enum class PortKind : std::uint8_t { kTrigger, kLatest, kQueue, kSync, kFeedback };

struct InputDef {
  std::string name;
  TypeId type;
  PortKind kind = PortKind::kLatest;
  bool triggers = false;  ///< trigger, queue, sync
  bool external = false;  ///< fed by Engine::push()
  OverflowAction overflow = OverflowAction::kDropOldest;
  std::optional<TimeNs> max_staleness;  ///< feedback only
  std::size_t capacity = 1;             ///< packets the port holds
};

/// One consumer of an output port.
struct Edge {
  std::uint32_t node = 0;
  std::uint32_t port = 0;
  RobotFilter accept = RobotFilter::kAll;
  bool feedback = false;  ///< never triggers its consumer
};

struct OutputDef {
  std::string name;
  TypeId type;
  std::vector<Edge> edges;
};

struct NodeDef {
  std::uint32_t index = 0;
  std::string name, type;
  std::uint32_t robot_id = 0;
  const NodeSpec* spec = nullptr;  ///< parameters (the spec outlives the graph)
  std::uint64_t seed = 0;
  std::uint32_t executor = 0;
  ErrorPolicy on_error = ErrorPolicy::kStop;
  TimeNs service_time = 0;
  double tick_hz = 0.0;  ///< > 0: a ticking source
  TimeNs tick_offset = 0;
  std::vector<InputDef> inputs;
  std::vector<OutputDef> outputs;
  std::vector<std::uint32_t> sync_ports;
  TimeNs sync_tolerance = 0;

  bool ticking() const { return tick_hz > 0.0; }
  /// Index of the port with that name, or -1.
  int find_input(std::string_view port) const;
  int find_output(std::string_view port) const;
};

struct ExecutorDef {
  std::string name;
  /// What the pipeline asked for; std::nullopt: the executor's default.
  std::optional<int> requested_threads;
  int threads = 1;  ///< what runs: the request, or hardware_concurrency() for "default"
};

class Graph {
 public:
  /// Resolves `spec` against the descriptors of `registry`. The spec must have passed
  /// validate_pipeline(): a broken invariant (unknown node type, port or executor) is a bug of
  /// the caller and aborts with a message naming it.
  static Graph build(const PipelineSpec& spec, const PluginRegistry& registry);

  const std::vector<NodeDef>& nodes() const { return nodes_; }
  const NodeDef& node(std::uint32_t i) const { return nodes_[i]; }
  /// Graph order over non-feedback edges (ties by spec order); nodes in a cycle last.
  const std::vector<std::uint32_t>& order() const { return order_; }
  const std::vector<ExecutorDef>& executors() const { return executors_; }
  /// Index of the node with that name, or -1.
  int find_node(std::string_view name) const;

 private:
  void add_node(const PipelineSpec& spec, std::uint32_t index, const NodeDescriptor& desc);
  void bind_inputs(std::uint32_t consumer, std::vector<std::vector<std::uint32_t>>& successors);
  void sort(const std::vector<std::vector<std::uint32_t>>& successors);

  std::vector<NodeDef> nodes_;
  std::vector<std::uint32_t> order_;
  std::vector<ExecutorDef> executors_;
};

/// The thread count a pipeline requested for `executor`, if any. The loader inserts a
/// "default" entry (without a source mark) when the file has none, so only an entry
/// with a mark, or any entry of a spec built in code, is a request.
std::optional<int> requested_threads(const PipelineSpec& spec, const ExecutorSpec& executor);

}  // namespace mcdt::engine_detail
