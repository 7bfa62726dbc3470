#pragma once
/// \file
/// Node parameters: declared by the plugin (ParamSpec), checked by the engine against the
/// YAML before any node is created, handed to open() as Params with defaults filled in.
///
/// \code
///   double gain = params.get<double>("gain");           // declared kDouble, always present
///   auto ids = params.get<std::vector<double>>("ids");  // declared kDoubleList
/// \endcode

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace mcdt {

enum class ParamType { kBool, kInt, kDouble, kString, kDoubleList, kStringList };
const char* to_string(ParamType t);

using ParamValue =
    std::variant<bool, std::int64_t, double, std::string, std::vector<double>, std::vector<std::string>>;

/// "true", "42", "1.5", "\"abc\"", "[1, 2]".
std::string to_string(const ParamValue& v);

/// One declared parameter.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  std::optional<ParamValue> default_value;  ///< none: the parameter is required in YAML
  std::optional<double> min;                ///< inclusive bound for numbers / list elements
  std::optional<double> max;                ///< inclusive bound for numbers / list elements
  std::vector<std::string> choices;         ///< allowed values of a kString (empty: any)
  std::optional<std::size_t> list_size;     ///< exact length of a list, when fixed
  std::string doc;                          ///< one sentence, with the unit
};

/// Shorthands for declaring parameters in NodeDescriptor::param():
///
///   .param(mcdt::param_double("gain", 1.0, -1e6, 1e6, "multiplier (unitless)"))
///   .param(mcdt::param_string("mode", "fast", {"fast", "exact"}, "which solver"))
///   .param(mcdt::param_list("offset", {0.18, 0, -0.07}, -5, 5, "camera in the body, m"))  // length fixed
inline ParamSpec param_double(std::string name, double def, double min, double max, std::string doc) {
  return ParamSpec{std::move(name), ParamType::kDouble, def, min, max, {}, {}, std::move(doc)};
}
inline ParamSpec param_int(std::string name, std::int64_t def, double min, double max, std::string doc) {
  return ParamSpec{std::move(name), ParamType::kInt, def, min, max, {}, {}, std::move(doc)};
}
inline ParamSpec param_bool(std::string name, bool def, std::string doc) {
  return ParamSpec{std::move(name), ParamType::kBool, def, {}, {}, {}, {}, std::move(doc)};
}
/// `choices` empty: any string.
inline ParamSpec param_string(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  return ParamSpec{std::move(name), ParamType::kString, std::move(def), {}, {}, std::move(choices), {}, std::move(doc)};
}
/// A list of numbers whose length is that of the default.
inline ParamSpec param_list(std::string name, std::vector<double> def, double min, double max, std::string doc) {
  const std::size_t n = def.size();
  return ParamSpec{std::move(name), ParamType::kDoubleList, std::move(def), min, max, {}, n, std::move(doc)};
}

/// Checks `value` against `spec` (type, range, choices, list size). An int given for a
/// double is accepted and widened. Returns the normalised value or a message that says
/// what was expected ("expected a number in [0, 1], got 3").
std::variant<ParamValue, std::string> check_param(const ParamSpec& spec, const ParamValue& value);

/// Validated parameters of one node instance. All declared parameters are present.
class Params {
 public:
  Params() = default;
  explicit Params(std::map<std::string, ParamValue> values) : values_(std::move(values)) {}

  bool has(const std::string& name) const { return values_.count(name) != 0; }

  /// Typed access. Throws std::out_of_range / std::bad_variant_access only on programming
  /// errors (a name or type the node did not declare); the node adapter turns that into
  /// a Status naming the node, so it never crosses the plugin boundary.
  template <class T>
  const T& get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw std::out_of_range("parameter '" + name + "' not declared");
    return std::get<T>(it->second);
  }

  template <class T>
  T get_or(const std::string& name, T fallback) const {
    auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    if (auto* p = std::get_if<T>(&it->second)) return *p;
    return fallback;
  }

  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  std::map<std::string, ParamValue> values_;
};

}  // namespace mcdt
