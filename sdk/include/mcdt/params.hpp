#pragma once
/// \file
/// Node parameters: declared by the plugin (ParamSpec), checked by the engine against the
/// YAML before any node is created, handed to open() as Params with defaults filled in.
///
/// \code
///   .param(mcdt::ParamSpec::Double("gain").def(1.0).range(-1e6, 1e6).doc("multiplier (unitless)"))
///   .param(mcdt::ParamSpec::IntList("class_ids").def({15}).at_least(0).doc("person classes"))
///
///   double gain = params.get<double>("gain");                      // declared Double, always present
///   auto ids = params.get<std::vector<std::int64_t>>("class_ids");  // declared IntList
/// \endcode

#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace mcdt {

enum class ParamType { kBool, kInt, kDouble, kString, kDoubleList, kStringList, kIntList };
const char* to_string(ParamType t);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                std::vector<std::string>, std::vector<std::int64_t>>;

/// "true", "42", "1.5", "\"abc\"", "[1, 2]".
std::string to_string(const ParamValue& v);

/// One declared parameter, written in one fluent style: a named constructor for the type,
/// then what applies, in any order:
///
///     ParamSpec::Double("gain").def(1.0).range(-1e6, 1e6).doc("multiplier (unitless)")
///     ParamSpec::String("mode").def("fast").one_of({"fast", "exact"}).doc("which solver")
///     ParamSpec::DoubleList("offset").def({0.18, 0, -0.07}).length(3).range(-5, 5).doc("camera in the body, m")
///     ParamSpec::Double("threshold").range(0, 1).doc("score")     // no def(): required in YAML
///
/// A default is stored as the declared type (an integer default of a Double is a double).
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  std::optional<ParamValue> default_value;  ///< none: the parameter is required in YAML
  std::optional<double> min;                ///< inclusive bound for numbers / list elements
  std::optional<double> max;                ///< inclusive bound for numbers / list elements
  std::vector<std::string> choices;         ///< allowed values of a kString / kStringList element (empty: any)
  std::optional<std::size_t> list_size;     ///< exact length of a list, when fixed
  std::string description;                  ///< one sentence, with the unit

  static ParamSpec Bool(std::string name) { return typed(std::move(name), ParamType::kBool); }
  static ParamSpec Int(std::string name) { return typed(std::move(name), ParamType::kInt); }
  static ParamSpec Double(std::string name) { return typed(std::move(name), ParamType::kDouble); }
  static ParamSpec String(std::string name) { return typed(std::move(name), ParamType::kString); }
  static ParamSpec DoubleList(std::string name) { return typed(std::move(name), ParamType::kDoubleList); }
  static ParamSpec IntList(std::string name) { return typed(std::move(name), ParamType::kIntList); }
  static ParamSpec StringList(std::string name) { return typed(std::move(name), ParamType::kStringList); }

  ParamSpec& def(bool v) { return set_default(v); }
  ParamSpec& def(int v) { return set_default(std::int64_t{v}); }
  ParamSpec& def(long v) { return set_default(static_cast<std::int64_t>(v)); }
  ParamSpec& def(long long v) { return set_default(static_cast<std::int64_t>(v)); }
  ParamSpec& def(double v) { return set_default(v); }
  ParamSpec& def(const char* v) { return set_default(std::string(v)); }
  ParamSpec& def(std::string v) { return set_default(std::move(v)); }
  ParamSpec& def(std::vector<double> v) { return set_default(std::move(v)); }
  ParamSpec& def(std::vector<std::int64_t> v) { return set_default(std::move(v)); }
  ParamSpec& def(std::vector<std::string> v) { return set_default(std::move(v)); }
  /// `{0.5, 1, 2}`: a list of numbers with a fractional element.
  ParamSpec& def(std::initializer_list<double> v) { return set_default(std::vector<double>(v)); }
  /// `{1, 2}`, `{"a", "b"}`: integers (stored as the list type declared) or strings.
  template <class T>
  ParamSpec& def(std::initializer_list<T> v) {
    if constexpr (std::is_integral_v<T>)
      return set_default(std::vector<std::int64_t>(v.begin(), v.end()));
    else
      return set_default(std::vector<std::string>(v.begin(), v.end()));
  }

  /// Inclusive bounds of a number or of every list element.
  ParamSpec& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  ParamSpec& at_least(double lo) {
    min = lo;
    return *this;
  }
  ParamSpec& at_most(double hi) {
    max = hi;
    return *this;
  }
  /// The strings a String (or every StringList element) may take.
  ParamSpec& one_of(std::vector<std::string> allowed) {
    choices = std::move(allowed);
    return *this;
  }
  /// The exact length of a list.
  ParamSpec& length(std::size_t n) {
    list_size = n;
    return *this;
  }
  /// One sentence, with the unit.
  ParamSpec& doc(std::string text) {
    description = std::move(text);
    return *this;
  }

 private:
  static ParamSpec typed(std::string name, ParamType type) {
    ParamSpec p;
    p.name = std::move(name);
    p.type = type;
    return p;
  }
  /// Stores `v` as the declared type: integers widen to doubles for Double and
  /// DoubleList; anything else is kept as given (check_param reports a mismatch).
  ParamSpec& set_default(ParamValue v);
};

/// The shorthands of before the fluent style, kept only so that code written against
/// them still builds; nothing in the tree uses them (new code: ParamSpec::Double(...)).
inline ParamSpec param_double(std::string name, double def, double min, double max, std::string doc) {
  return ParamSpec::Double(std::move(name)).def(def).range(min, max).doc(std::move(doc));
}
inline ParamSpec param_int(std::string name, std::int64_t def, double min, double max, std::string doc) {
  return ParamSpec::Int(std::move(name)).def(def).range(min, max).doc(std::move(doc));
}
inline ParamSpec param_bool(std::string name, bool def, std::string doc) {
  return ParamSpec::Bool(std::move(name)).def(def).doc(std::move(doc));
}
inline ParamSpec param_string(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  return ParamSpec::String(std::move(name)).def(std::move(def)).one_of(std::move(choices)).doc(std::move(doc));
}
inline ParamSpec param_list(std::string name, std::vector<double> def, double min, double max, std::string doc) {
  const std::size_t n = def.size();
  return ParamSpec::DoubleList(std::move(name)).def(std::move(def)).range(min, max).length(n).doc(std::move(doc));
}

/// What check_param found wrong: "expected <expected>, got <got>".
struct ParamError {
  std::string expected;  ///< "a number in [0, 1]", "a number (finite)"
  std::string got;       ///< "3", "a string \"fast\"", "2.5 at index 1"
  std::string str() const { return "expected " + expected + ", got " + got; }
};

/// Checks `value` against `spec` (type, range, choices, list size). An int given for a
/// double is accepted and widened. Returns the normalised value or what was expected.
std::variant<ParamValue, ParamError> check_param(const ParamSpec& spec, const ParamValue& value);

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
