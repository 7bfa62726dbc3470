// Reading YAML values: typed getters whose errors say where and what was expected.
#include "config/yaml_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace mcdt::config_detail {

SourceMark ReadContext::mark(const YAML::Node& n) const {
  YAML::Mark m = n.Mark();
  if (m.is_null()) return SourceMark{file, 0, 0};
  return SourceMark{file, m.line + 1, m.column + 1};
}

void ReadContext::error(const YAML::Node& at, std::string message, std::string node, std::string plugin) const {
  diags->error(mark(at), std::move(message), std::move(node), std::move(plugin));
}

void ReadContext::warning(const YAML::Node& at, std::string message, std::string node, std::string plugin) const {
  diags->warning(mark(at), std::move(message), std::move(node), std::move(plugin));
}

std::string ReadContext::resolve(const std::string& p) const {
  fs::path path(p);
  if (path.is_absolute() || dir.empty()) return path.lexically_normal().string();
  return (fs::path(dir) / path).lexically_normal().string();
}

const char* kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Null: return "nothing (null)";
    default: return "nothing";
  }
}

bool is_quoted(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "!"; }

std::optional<double> parse_double(const std::string& s) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::nan("");
  if (s == ".inf" || s == ".Inf" || s == ".INF" || s == "+.inf" || s == "+.Inf")
    return std::numeric_limits<double>::infinity();
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF") return -std::numeric_limits<double>::infinity();
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  double d = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  if (errno == ERANGE && std::isinf(d)) return d;  // 1e999: reported as not finite
  return d;
}

std::optional<std::int64_t> parse_int(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
  return static_cast<std::int64_t>(v);
}

std::optional<bool> parse_bool(const std::string& s, bool lenient) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (lenient) {
    if (s == "yes" || s == "Yes" || s == "on" || s == "On") return true;
    if (s == "no" || s == "No" || s == "off" || s == "Off") return false;
  }
  return std::nullopt;
}

void check_keys(const ReadContext& c, const YAML::Node& map, const std::vector<std::string>& allowed,
                const std::string& where, const About& about) {
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    Diagnostic d = c.error_at(it->first).for_node(about.node, about.plugin);
    if (!it->first.IsScalar()) {
      c.report(d.expecting("a plain key in " + where).but_got(kind_of(it->first)));
      continue;
    }
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) c.report(Diagnostic(d).saying("duplicate key '" + key + "' in " + where));
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      c.report(d.saying("unknown key '" + key + "' in " + where).suggest(key, allowed).listing("Expected one of", allowed));
  }
}

namespace {

/// What a scalar that is not the wanted kind is called in "got ...".
std::string got_scalar(const YAML::Node& n) {
  if (!n.IsScalar()) return kind_of(n);
  return "'" + n.Scalar() + "'";
}

}  // namespace

std::optional<std::string> get_string(const ReadContext& c, const YAML::Node& n, const std::string& what,
                                      const About& about) {
  if (n.IsScalar()) return n.Scalar();
  c.report(c.error_at(n).for_node(about.node, about.plugin).about(what).expecting("a string").but_got(kind_of(n)));
  return std::nullopt;
}

std::optional<double> get_number(const ReadContext& c, const YAML::Node& n, const std::string& what, double min,
                                 bool exclusive, const About& about) {
  const std::string bound = std::string(exclusive ? "> " : ">= ") + (min == 0 ? "0" : std::to_string(min));
  Diagnostic d = c.error_at(n).for_node(about.node, about.plugin).about(what).expecting("a number " + bound);
  if (!n.IsScalar() || is_quoted(n)) {
    c.report(d.but_got(n.IsScalar() ? "a string" : kind_of(n)));
    return std::nullopt;
  }
  auto v = parse_double(n.Scalar());
  if (!v) {
    c.report(d.but_got("'" + n.Scalar() + "'"));
    return std::nullopt;
  }
  if (!std::isfinite(*v)) {
    c.report(d.expecting("a finite number " + bound).but_got(n.Scalar()));
    return std::nullopt;
  }
  if (exclusive ? !(*v > min) : !(*v >= min)) {
    c.report(d.but_got(n.Scalar()));
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> get_int(const ReadContext& c, const YAML::Node& n, const std::string& what,
                                    std::int64_t min, const About& about) {
  Diagnostic d = c.error_at(n).for_node(about.node, about.plugin).about(what).expecting("an integer >= " +
                                                                                        std::to_string(min));
  if (!n.IsScalar() || is_quoted(n)) {
    c.report(d.but_got(n.IsScalar() ? "a string" : kind_of(n)));
    return std::nullopt;
  }
  auto v = parse_int(n.Scalar());
  if (!v || *v < min) {
    c.report(d.but_got("'" + n.Scalar() + "'"));
    return std::nullopt;
  }
  return v;
}

std::optional<bool> get_bool(const ReadContext& c, const YAML::Node& n, const std::string& what,
                             const About& about) {
  if (n.IsScalar())
    if (auto b = parse_bool(n.Scalar(), true)) return b;
  c.report(c.error_at(n).for_node(about.node, about.plugin).about(what).expecting("true or false").but_got(
      got_scalar(n)));
  return std::nullopt;
}

void report_bad_choice(const ReadContext& c, const YAML::Node& n, const std::string& what,
                       const std::vector<std::string>& names, const About& about) {
  Diagnostic d = c.error_at(n).for_node(about.node, about.plugin).about(what).expecting("one of " +
                                                                                        join_list(names, " | "));
  if (n.IsScalar()) d.suggest(n.Scalar(), names);
  c.report(d.but_got(got_scalar(n)));
}

namespace {

/// A scalar's value: as the declared type where that decides it (strings stay strings,
/// yes/no are booleans for a bool), otherwise the most specific reading.
ParamValue scalar_value(const YAML::Node& s, const ParamSpec* ps) {
  const std::string& t = s.Scalar();
  if (is_quoted(s)) return t;
  if (ps && ps->type == ParamType::kString) return t;
  if (ps && ps->type == ParamType::kBool) {
    if (auto b = parse_bool(t, true)) return *b;
    return t;
  }
  if (auto b = parse_bool(t, false)) return *b;
  if (auto i = parse_int(t)) return *i;
  if (auto d = parse_double(t)) return *d;
  return t;
}

/// A list's value: numbers when every element is one (or the type wants numbers).
std::optional<ParamValue> list_value(const ReadContext& c, const YAML::Node& v, const ParamSpec* ps,
                                     const std::string& subject, const About& about) {
  const bool want_strings = ps && ps->type == ParamType::kStringList;
  const bool want_numbers = ps && (ps->type == ParamType::kDoubleList || ps->type == ParamType::kIntList);
  std::vector<double> nums;
  std::vector<std::string> strs;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const YAML::Node e = v[k];
    const std::string index = " at index " + std::to_string(k);
    if (!e.IsScalar()) {
      c.report(c.error_at(e).for_node(about.node, about.plugin).about(subject).saying(
          "list elements must be plain values").but_got(kind_of(e) + index));
      return std::nullopt;
    }
    strs.push_back(e.Scalar());
    auto d = is_quoted(e) ? std::nullopt : parse_double(e.Scalar());
    if (d) nums.push_back(*d);
    if (want_numbers && !d) {
      const char* what = ps->type == ParamType::kIntList ? "a list of integers" : "a list of numbers";
      c.report(c.error_at(e).for_node(about.node, about.plugin).about(subject).expecting(what).but_got(
          "'" + e.Scalar() + "'" + index));
      return std::nullopt;
    }
  }
  const bool all_numbers = nums.size() == strs.size();
  if (want_strings) return strs;
  if (want_numbers || all_numbers) return nums;  // a non-list type: check_param says "got a list"
  return strs;
}

}  // namespace

std::optional<ParamValue> to_param(const ReadContext& c, const YAML::Node& v, const ParamSpec* ps,
                                   const std::string& pname, const About& about) {
  const std::string subject = "parameter '" + pname + "'";
  Diagnostic d = c.error_at(v).for_node(about.node, about.plugin).about(subject);
  if (v.IsNull() || !v.IsDefined()) {
    c.report(d.saying("no value given").expecting(ps ? std::string("a ") + to_string(ps->type) : ""));
    return std::nullopt;
  }
  if (v.IsMap()) {
    c.report(d.expecting(ps ? std::string("a ") + to_string(ps->type) : "a value").but_got("a map"));
    return std::nullopt;
  }
  if (v.IsScalar()) return scalar_value(v, ps);
  return list_value(c, v, ps, subject, about);
}

std::optional<YAML::Node> parse_yaml(const std::string& text, const std::string& file, Diagnostics& diags) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    SourceMark m{file, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1};
    diags.error(m, "YAML syntax error: " + e.msg);
    return std::nullopt;
  }
}

std::optional<std::string> read_text_file(const std::string& path, Diagnostics& diags, SourceMark where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (where.file.empty()) where.file = path;
    diags.error(where, "cannot open '" + path + "': " + std::strerror(errno));
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace mcdt::config_detail
