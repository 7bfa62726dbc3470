#pragma once
// Internal: what the YAML loader tells validate_spec so errors point at the exact place
// (the `plugin:` value, the parameter's key or value) rather than only the node's map.

#include <map>
#include <string>

#include "mcdt/config.hpp"

namespace mcdt::config_detail {

struct ParamMark {
  SourceMark key;    ///< where the parameter's name is
  SourceMark value;  ///< where its value is
};

struct ValidateHints {
  /// node name -> mark of its `plugin:` value
  std::map<std::string, SourceMark> type_marks;
  /// node name -> parameter name -> marks
  std::map<std::string, std::map<std::string, ParamMark>> param_marks;
  /// node name -> mark of its `executor:` value
  std::map<std::string, SourceMark> executor_marks;
};

Status validate_spec_impl(PipelineSpec& spec, const PluginRegistry& registry, Diagnostics& diags,
                          const ValidateHints* hints);

/// Punctuation clean-up of a message ("...mean 'x'?. Known" -> "...mean 'x'? Known").
std::string tidy(std::string message);

/// True for [A-Za-z_][A-Za-z0-9_]*.
bool is_identifier(const std::string& s);

/// "unknown node type 'x'; did you mean 'y'? Known node types: a, b, c ..." plus refused
/// libraries that might have provided it.
std::string unknown_type_message(const std::string& type, const PluginRegistry& registry);

}  // namespace mcdt::config_detail
