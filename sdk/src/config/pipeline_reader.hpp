#pragma once
// Internal: reading a pipeline file (and the parts fleet files share with it) into a
// PipelineSpec, with source marks. Nothing is checked against the graph here: that is
// validate_pipeline's job.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/yaml_reader.hpp"
#include "mcdt/pipeline_spec.hpp"

namespace mcdt::config_detail {

/// Scope of names: "" (plain pipeline), "mav1/" (a robot), "world/" (the world).
struct Scope {
  std::string prefix;
  std::uint32_t robot_id = 0;
  bool world = false;
  const std::vector<std::string>* robot_names = nullptr;  ///< for "*/node.port" in the world
};

extern const std::vector<std::string> kPipelineKeys;
extern const Choices<ErrorPolicy> kErrorPolicies;

/// True for [A-Za-z_][A-Za-z0-9_]*.
bool is_identifier(const std::string& s);

/// One node map. `forced_name` names the transport shorthand (which has no `name:`).
std::optional<NodeSpec> read_node(const ReadContext& c, const YAML::Node& y, const Scope& s,
                                  const std::string& forced_name = {});
void read_nodes(const ReadContext& c, const YAML::Node& list, const Scope& s, std::vector<NodeSpec>& out);
/// One entry of a node's `inputs:` (a producer, or a map with a policy), appended to `ns`.
void read_binding(const ReadContext& c, const YAML::Node& v, const std::string& port, const Scope& s,
                  NodeSpec& ns, const NodeDescriptor* d);
void read_executors(const ReadContext& c, const YAML::Node& list, std::vector<ExecutorSpec>& out);
/// Loads the directories and libraries of `plugin_paths:` into the context's registry.
void read_plugin_paths(const ReadContext& c, const YAML::Node& v);
/// mode, seed, duration_s, on_error, executors: shared by pipeline and fleet files.
void read_run_settings(const ReadContext& c, const YAML::Node& root, PipelineSpec& spec);

/// A whole pipeline file.
void read_pipeline_file(const ReadContext& c, const YAML::Node& root, PipelineSpec& spec);
/// A whole fleet file: the robots' pipelines expanded, the world, the transport.
void read_fleet_file(const ReadContext& c, const YAML::Node& root, PipelineSpec& spec);

}  // namespace mcdt::config_detail
