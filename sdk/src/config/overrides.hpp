#pragma once
// Internal: "<node>.<param>: value" and "<node>.plugin: type" settings, applied to nodes
// already read. One implementation for a fleet robot's `overrides:` and for overlays.

#include <string>
#include <vector>

#include "config/yaml_reader.hpp"
#include "mcdt/pipeline_spec.hpp"

namespace mcdt::config_detail {

/// The nodes an `overrides:` map may change, and how its messages name them.
struct OverrideTarget {
  std::vector<NodeSpec>* nodes = nullptr;
  std::string prefix;        ///< "mav1/" for a robot's overrides: keys name nodes without it
  std::string context;       ///< " of robot 'mav1'" after "override 'det.gain'", or ""
  std::string file;          ///< the file that defines the nodes, for "unknown node 'x' in <file>"
  bool overlay = false;      ///< keys may use "*/node" (every robot) and set "<node>.plugin"
};

/// Applies every entry of `map` to `target`: a type change resets the node's parameters
/// to the new type's defaults; a parameter value is checked against the node type's
/// declaration (check_param) before it is set, so an error points at the value written
/// here. Type changes apply first, so "x.plugin" and "x.param" work in any order.
void apply_overrides(const ReadContext& c, const YAML::Node& map, const PluginRegistry& registry,
                     OverrideTarget& target);

}  // namespace mcdt::config_detail
