#pragma once
/// \file
/// Diagnostics: every configuration error, with where it is and what was expected.
///
/// Printed as `file:line:col: error: node 'det' (plugin 'sim_ssd'): parameter 'score'
/// expected a number in [0, 1], got 3`. Loaders collect all of them before failing.

#include <string>
#include <vector>

namespace mcdt {

/// A place in a configuration file (1-based line and column; 0 when unknown).
struct SourceMark {
  std::string file;
  int line = 0;
  int column = 0;
  std::string str() const;  ///< "file:line:col"
};

struct Diagnostic {
  enum class Severity { kError, kWarning };
  Severity severity = Severity::kError;
  SourceMark mark;
  std::string node;     ///< node name, when the error concerns one
  std::string plugin;   ///< node type, when known
  std::string message;  ///< what is wrong and what was expected
  std::string str() const;
};

class Diagnostics {
 public:
  void error(SourceMark mark, std::string message, std::string node = {}, std::string plugin = {});
  void warning(SourceMark mark, std::string message, std::string node = {}, std::string plugin = {});
  bool has_errors() const;
  const std::vector<Diagnostic>& all() const { return items_; }
  void append(const Diagnostics& other);
  /// One diagnostic per line.
  std::string str() const;

 private:
  std::vector<Diagnostic> items_;
};

/// The closest candidate by edit distance, or "" when none is close enough; used for
/// "unknown key 'prams'; did you mean 'params'?".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

/// "; did you mean 'x'?" when a candidate is close, "" otherwise: ready to append.
std::string did_you_mean_hint(const std::string& word, const std::vector<std::string>& candidates);

/// "a, b, c": the candidates listed in an error message.
std::string join_list(const std::vector<std::string>& items, const std::string& separator = ", ");

}  // namespace mcdt
