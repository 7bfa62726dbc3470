// Parameter checking: the boundary between YAML (or code) and a node's open().
#include "mcdt/params.hpp"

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
  }
  if (spec.list_size && (spec.type == ParamType::kDoubleList || spec.type == ParamType::kStringList))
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
    std::string operator()(const std::vector<std::string>& l) const {
      std::string out = "[";
      for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + quote(l[i]);
      return out + "]";
    }
  };
  return std::visit(V{}, v);
}

std::variant<ParamValue, std::string> check_param(const ParamSpec& spec, const ParamValue& value) {
  const std::string expected = "expected " + what_expected(spec);
  auto got = [&](const std::string& what) { return expected + ", got " + what; };
  auto got_value = [&] { return got(to_string(value)); };
  auto got_kind = [&] { return got(std::string(value_kind(value)) + " " + to_string(value)); };

  switch (spec.type) {
    case ParamType::kBool:
      if (auto* b = std::get_if<bool>(&value)) return ParamValue{*b};
      return got_kind();

    case ParamType::kInt: {
      std::int64_t i = 0;
      if (auto* p = std::get_if<std::int64_t>(&value)) {
        i = *p;
      } else if (auto* d = std::get_if<double>(&value)) {
        // 3.0 is accepted as 3; 3.5, NaN and inf are not.
        if (!std::isfinite(*d) || std::floor(*d) != *d || std::fabs(*d) > 9.0e15) return got_kind();
        i = static_cast<std::int64_t>(*d);
      } else {
        return got_kind();
      }
      if (!in_range(spec, static_cast<double>(i))) return got(std::to_string(i));
      return ParamValue{i};
    }

    case ParamType::kDouble: {
      double d = 0;
      if (auto* p = std::get_if<double>(&value))
        d = *p;
      else if (auto* i = std::get_if<std::int64_t>(&value))
        d = static_cast<double>(*i);
      else
        return got_kind();
      if (!std::isfinite(d)) return expected + " (finite), got " + fmt_number(d);
      if (!in_range(spec, d)) return got(fmt_number(d));
      return ParamValue{d};
    }

    case ParamType::kString: {
      auto* s = std::get_if<std::string>(&value);
      if (!s) return got_kind();
      if (!spec.choices.empty()) {
        bool ok = false;
        for (const auto& c : spec.choices) ok = ok || c == *s;
        if (!ok) return got_value();
      }
      return ParamValue{*s};
    }

    case ParamType::kDoubleList: {
      std::vector<double> out;
      if (auto* l = std::get_if<std::vector<double>>(&value)) {
        out = *l;
      } else if (std::get_if<std::vector<std::string>>(&value) &&
                 std::get<std::vector<std::string>>(value).empty()) {
        // An empty YAML list carries no element type: accept it for either list type.
      } else {
        return got_kind();
      }
      if (spec.list_size && out.size() != *spec.list_size)
        return got("a list of length " + std::to_string(out.size()));
      for (std::size_t k = 0; k < out.size(); ++k) {
        if (!std::isfinite(out[k]))
          return expected + " (finite), got " + fmt_number(out[k]) + " at index " + std::to_string(k);
        if (!in_range(spec, out[k]))
          return got(fmt_number(out[k]) + " at index " + std::to_string(k));
      }
      return ParamValue{out};
    }

    case ParamType::kStringList: {
      std::vector<std::string> out;
      if (auto* l = std::get_if<std::vector<std::string>>(&value)) {
        out = *l;
      } else if (std::get_if<std::vector<double>>(&value) &&
                 std::get<std::vector<double>>(value).empty()) {
      } else {
        return got_kind();
      }
      if (spec.list_size && out.size() != *spec.list_size)
        return got("a list of length " + std::to_string(out.size()));
      if (!spec.choices.empty()) {
        for (std::size_t k = 0; k < out.size(); ++k) {
          bool ok = false;
          for (const auto& c : spec.choices) ok = ok || c == out[k];
          if (!ok) {
            std::string choices;
            for (std::size_t i = 0; i < spec.choices.size(); ++i)
              choices += (i ? ", " : "") + quote(spec.choices[i]);
            return "expected list elements from " + choices + ", got " + quote(out[k]) + " at index " +
                   std::to_string(k);
          }
        }
      }
      return ParamValue{out};
    }
  }
  return std::string("unknown parameter type");
}

}  // namespace mcdt
