#pragma once
// Internal: reading YAML values with errors that say where and what was expected. Every
// getter reports its own error in the context's Diagnostics and returns nullopt.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mcdt/diagnostics.hpp"
#include "mcdt/params.hpp"
#include "mcdt/plugin_host.hpp"

namespace mcdt::config_detail {

/// One file being read: its name in messages, where relative paths resolve, and where
/// errors go (a scratch sink for the second robot expanded from one file).
struct ReadContext {
  std::string file;
  std::string dir;
  Diagnostics* diags;
  PluginRegistry* registry;  ///< plugin_paths: load into it

  /// 1-based file:line:col of a YAML node (yaml-cpp's marks are 0-based).
  SourceMark mark(const YAML::Node& n) const;
  /// An error record at `at`, to fill in and report().
  Diagnostic error_at(const YAML::Node& at) const { return Diagnostic::error(mark(at)); }
  void report(Diagnostic d) const { diags->add(std::move(d)); }
  /// A plain message at `at`.
  void error(const YAML::Node& at, std::string message, std::string node = {}, std::string plugin = {}) const;
  void warning(const YAML::Node& at, std::string message, std::string node = {}, std::string plugin = {}) const;
  /// `p` relative to this file's directory.
  std::string resolve(const std::string& p) const;
};

/// The node and plugin an error is about, when any.
struct About {
  std::string node;
  std::string plugin;
};

/// "a map", "a list", "a scalar", "nothing (null)".
const char* kind_of(const YAML::Node& n);
/// A scalar written in quotes: always a string.
bool is_quoted(const YAML::Node& n);

std::optional<double> parse_double(const std::string& s);  ///< also .nan, .inf, -.inf
std::optional<std::int64_t> parse_int(const std::string& s);
/// true/false; `lenient` also takes yes/no/on/off.
std::optional<bool> parse_bool(const std::string& s, bool lenient);

/// Reports unknown and duplicate keys of a map. `where` is "pipeline file", "node 'x'", ...
void check_keys(const ReadContext& c, const YAML::Node& map, const std::vector<std::string>& allowed,
                const std::string& where, const About& about = {});

std::optional<std::string> get_string(const ReadContext& c, const YAML::Node& n, const std::string& what,
                                      const About& about = {});
/// A finite number > `min` (`exclusive`) or >= `min`.
std::optional<double> get_number(const ReadContext& c, const YAML::Node& n, const std::string& what, double min,
                                 bool exclusive, const About& about = {});
std::optional<std::int64_t> get_int(const ReadContext& c, const YAML::Node& n, const std::string& what,
                                    std::int64_t min, const About& about = {});
/// true or false (yes/no/on/off too).
std::optional<bool> get_bool(const ReadContext& c, const YAML::Node& n, const std::string& what,
                             const About& about = {});

template <class E>
using Choices = std::vector<std::pair<std::string, E>>;

void report_bad_choice(const ReadContext& c, const YAML::Node& n, const std::string& what,
                       const std::vector<std::string>& names, const About& about);

/// One of `choices` by name.
template <class E>
std::optional<E> get_enum(const ReadContext& c, const YAML::Node& n, const std::string& what,
                          const Choices<E>& choices, const About& about = {}) {
  if (n.IsScalar())
    for (const auto& [name, value] : choices)
      if (name == n.Scalar()) return value;
  std::vector<std::string> names;
  for (const auto& choice : choices) names.push_back(choice.first);
  report_bad_choice(c, n, what, names, about);
  return std::nullopt;
}

/// YAML value -> ParamValue, guided by the declared type when known (`ps` may be null).
/// Structural errors (a map, a list of maps) are reported here; types and ranges are
/// check_param's.
std::optional<ParamValue> to_param(const ReadContext& c, const YAML::Node& v, const ParamSpec* ps,
                                   const std::string& pname, const About& about);

/// Parses YAML text; syntax errors are reported with file:line:col.
std::optional<YAML::Node> parse_yaml(const std::string& text, const std::string& file, Diagnostics& diags);
/// The whole file, or an error at `where` (the file itself when `where` is empty).
std::optional<std::string> read_text_file(const std::string& path, Diagnostics& diags, SourceMark where);

}  // namespace mcdt::config_detail
