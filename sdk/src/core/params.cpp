// Parameter checking: the boundary between YAML (or code) and a node's open().
#include "mcdt/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

namespace mcdt {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kDoubleList: return "double list";
    case ParamType::kStringList: return "string list";
    case ParamType::kIntList: return "integer list";
  }
  return "unknown";
}

namespace {

std::string fmt_number(double d) {
  if (std::isnan(d)) return "nan";
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  // Shortest text that reads back as the same double: "10", "0.1", "1e+09".
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, r.ptr);
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

bool is_list(ParamType t) {
  return t == ParamType::kDoubleList || t == ParamType::kStringList || t == ParamType::kIntList;
}

/// "a number", "an integer", ... as used in "expected X".
std::string what_expected(const ParamSpec& spec) {
  std::string base;
  switch (spec.type) {
    case ParamType::kBool: return "a boolean (true or false)";
    case ParamType::kInt: base = "an integer"; break;
    case ParamType::kDouble: base = "a number"; break;
    case ParamType::kString:
      base = "a string";
      if (!spec.choices.empty()) {
        base = "one of ";
        for (std::size_t i = 0; i < spec.choices.size(); ++i)
          base += (i ? ", " : "") + quote(spec.choices[i]);
      }
      return base;
    case ParamType::kDoubleList: base = "a list of numbers"; break;
    case ParamType::kStringList: base = "a list of strings"; break;
    case ParamType::kIntList: base = "a list of integers"; break;
  }
  if (spec.list_size && is_list(spec.type))
    base += " of length " + std::to_string(*spec.list_size);
  if (spec.type != ParamType::kStringList && (spec.min || spec.max)) {
    if (spec.min && spec.max)
      base += " in [" + fmt_number(*spec.min) + ", " + fmt_number(*spec.max) + "]";
    else if (spec.min)
      base += " >= " + fmt_number(*spec.min);
    else
      base += " <= " + fmt_number(*spec.max);
  }
  return base;
}

const char* value_kind(const ParamValue& v) {
  switch (v.index()) {
    case 0: return "a boolean";
    case 1: return "an integer";
    case 2: return "a number";
    case 3: return "a string";
    case 4: return "a list of numbers";
    case 5: return "a list of strings";
    case 6: return "a list of integers";
  }
  return "a value";
}

bool in_range(const ParamSpec& spec, double d) {
  if (spec.min && d < *spec.min) return false;
  if (spec.max && d > *spec.max) return false;
  return true;
}

}  // namespace

std::string to_string(const ParamValue& v) {
  struct V {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return fmt_number(d); }
    std::string operator()(const std::string& s) const { return quote(s); }
    std::string operator()(const std::vector<double>& l) const {
      std::string out = "[";
      for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + fmt_number(l[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<std::int64_t>& l) const {
      std::string out = "[";
      for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + std::to_string(l[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<std::string>& l) const {
      std::string out = "[";
      for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + quote(l[i]);
      return out + "]";
    }
  };
  return std::visit(V{}, v);
}

ParamSpec& ParamSpec::set_default(ParamValue v) {
  if (type == ParamType::kDouble) {
    if (auto* i = std::get_if<std::int64_t>(&v)) v = static_cast<double>(*i);
  } else if (type == ParamType::kDoubleList) {
    if (auto* l = std::get_if<std::vector<std::int64_t>>(&v)) v = std::vector<double>(l->begin(), l->end());
  }
  default_value = std::move(v);
  return *this;
}

namespace {

using Checked = std::variant<ParamValue, ParamError>;

/// The empty YAML list `[]` carries no element type: it is read as an empty list of
/// strings or numbers, and accepted for every list type.
bool is_empty_list(const ParamValue& v) {
  if (auto* s = std::get_if<std::vector<std::string>>(&v)) return s->empty();
  if (auto* d = std::get_if<std::vector<double>>(&v)) return d->empty();
  if (auto* i = std::get_if<std::vector<std::int64_t>>(&v)) return i->empty();
  return false;
}

std::string at_index(std::size_t k) { return " at index " + std::to_string(k); }

/// A double that is an integer in the range where doubles are exact (3.0 yes; 3.5, NaN no).
std::optional<std::int64_t> exact_integer(double d) {
  if (!std::isfinite(d) || std::floor(d) != d || std::fabs(d) > 9.0e15) return std::nullopt;
  return static_cast<std::int64_t>(d);
}

std::optional<ParamError> check_length(const ParamSpec& spec, const std::string& expected, std::size_t n) {
  if (spec.list_size && n != *spec.list_size) return ParamError{expected, "a list of length " + std::to_string(n)};
  return std::nullopt;
}

Checked check_int(const ParamSpec& spec, const std::string& expected, const ParamValue& value,
                  const std::string& kind) {
  std::optional<std::int64_t> i;
  if (auto* p = std::get_if<std::int64_t>(&value)) i = *p;
  if (auto* d = std::get_if<double>(&value)) i = exact_integer(*d);
  if (!i) return ParamError{expected, kind};
  if (!in_range(spec, static_cast<double>(*i))) return ParamError{expected, std::to_string(*i)};
  return ParamValue{*i};
}

Checked check_double(const ParamSpec& spec, const std::string& expected, const ParamValue& value,
                     const std::string& kind) {
  double d = 0;
  if (auto* p = std::get_if<double>(&value))
    d = *p;
  else if (auto* i = std::get_if<std::int64_t>(&value))
    d = static_cast<double>(*i);
  else
    return ParamError{expected, kind};
  if (!std::isfinite(d)) return ParamError{expected + " (finite)", fmt_number(d)};
  if (!in_range(spec, d)) return ParamError{expected, fmt_number(d)};
  return ParamValue{d};
}

bool is_choice(const ParamSpec& spec, const std::string& s) {
  return spec.choices.empty() || std::find(spec.choices.begin(), spec.choices.end(), s) != spec.choices.end();
}

Checked check_double_list(const ParamSpec& spec, const std::string& expected, const ParamValue& value,
                          const std::string& kind) {
  std::vector<double> out;
  if (auto* l = std::get_if<std::vector<double>>(&value))
    out = *l;
  else if (auto* l = std::get_if<std::vector<std::int64_t>>(&value))
    out.assign(l->begin(), l->end());
  else if (!is_empty_list(value))
    return ParamError{expected, kind};
  if (auto e = check_length(spec, expected, out.size())) return *e;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (!std::isfinite(out[k])) return ParamError{expected + " (finite)", fmt_number(out[k]) + at_index(k)};
    if (!in_range(spec, out[k])) return ParamError{expected, fmt_number(out[k]) + at_index(k)};
  }
  return ParamValue{out};
}

Checked check_int_list(const ParamSpec& spec, const std::string& expected, const ParamValue& value,
                       const std::string& kind) {
  std::vector<std::int64_t> out;
  if (auto* l = std::get_if<std::vector<std::int64_t>>(&value)) {
    out = *l;
  } else if (auto* l = std::get_if<std::vector<double>>(&value)) {
    for (std::size_t k = 0; k < l->size(); ++k) {
      auto i = exact_integer((*l)[k]);
      if (!i) return ParamError{expected, "a number " + fmt_number((*l)[k]) + at_index(k)};
      out.push_back(*i);
    }
  } else if (!is_empty_list(value)) {
    return ParamError{expected, kind};
  }
  if (auto e = check_length(spec, expected, out.size())) return *e;
  for (std::size_t k = 0; k < out.size(); ++k)
    if (!in_range(spec, static_cast<double>(out[k]))) return ParamError{expected, std::to_string(out[k]) + at_index(k)};
  return ParamValue{out};
}

Checked check_string_list(const ParamSpec& spec, const std::string& expected, const ParamValue& value,
                          const std::string& kind) {
  std::vector<std::string> out;
  if (auto* l = std::get_if<std::vector<std::string>>(&value))
    out = *l;
  else if (!is_empty_list(value))
    return ParamError{expected, kind};
  if (auto e = check_length(spec, expected, out.size())) return *e;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (is_choice(spec, out[k])) continue;
    std::vector<std::string> quoted;
    for (const auto& c : spec.choices) quoted.push_back(quote(c));
    std::string all;
    for (std::size_t i = 0; i < quoted.size(); ++i) all += (i ? ", " : "") + quoted[i];
    return ParamError{"list elements from " + all, quote(out[k]) + at_index(k)};
  }
  return ParamValue{out};
}

}  // namespace

Checked check_param(const ParamSpec& spec, const ParamValue& value) {
  const std::string expected = what_expected(spec);
  const std::string kind = std::string(value_kind(value)) + " " + to_string(value);
  switch (spec.type) {
    case ParamType::kBool:
      if (auto* b = std::get_if<bool>(&value)) return ParamValue{*b};
      return ParamError{expected, kind};
    case ParamType::kInt: return check_int(spec, expected, value, kind);
    case ParamType::kDouble: return check_double(spec, expected, value, kind);
    case ParamType::kString: {
      auto* s = std::get_if<std::string>(&value);
      if (!s) return ParamError{expected, kind};
      if (!is_choice(spec, *s)) return ParamError{expected, to_string(value)};
      return ParamValue{*s};
    }
    case ParamType::kDoubleList: return check_double_list(spec, expected, value, kind);
    case ParamType::kIntList: return check_int_list(spec, expected, value, kind);
    case ParamType::kStringList: return check_string_list(spec, expected, value, kind);
  }
  return ParamError{"a known parameter type", "type " + std::to_string(static_cast<int>(spec.type))};
}

}  // namespace mcdt
