#pragma once
// Internal: the rule groups of validate_pipeline, run in order over one Validation.
// Each reports every problem it finds in `found`; none stops at the first.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "mcdt/config.hpp"

namespace mcdt::config_detail {

/// What the rules share: the spec being checked and what earlier rules learnt of it.
struct Validation {
  PipelineSpec& spec;
  const PluginRegistry& registry;
  Diagnostics found;                           ///< before repeated errors are merged
  std::set<std::string> executors;             ///< declared executor names
  std::map<std::string, std::size_t> index;    ///< node name -> its first node
  std::vector<std::string> names;              ///< node names, each once, in file order
  std::vector<const NodeDescriptor*> types;    ///< per node; null when unknown or a duplicate
  std::vector<std::vector<std::size_t>> successors;  ///< producer -> consumers, feedback edges left out

  /// False for the second node of a name (reported as a duplicate, checked no further).
  bool is_first(std::size_t i) const;
};

/// `mark`, or `fallback` when `mark` was never set (a spec built in code).
const SourceMark& or_else(const SourceMark& mark, const SourceMark& fallback);

/// Rule groups, in the order validate_pipeline runs them.
void check_run_settings(Validation& v);  ///< duration, executors (adds "default")
void check_nodes(Validation& v);         ///< names, executors used, numbers, types; fills index and types
void check_params(Validation& v);        ///< names, types and ranges, required ones; fills in defaults
void check_inputs(Validation& v);        ///< ports, producers, types, policies; fills successors
void check_cycles(Validation& v);        ///< cycles not broken by a feedback edge

/// "duration must be positive, got -1 s", or "" when `duration` is fine.
std::string duration_problem(TimeNs duration);

/// "unknown node type 'x'; did you mean 'y'? Known node types: a, b, c", and which
/// refused libraries might have provided it.
Diagnostic unknown_type(SourceMark mark, const std::string& type, const PluginRegistry& registry);

}  // namespace mcdt::config_detail
