#pragma once
/// \file
/// Diagnostics: every configuration error, with where it is and what was expected.
///
/// A Diagnostic is a record (place, node, plugin, subject, expected, got, suggestion,
/// known names, note, fix), built where the error is found and formatted once, by str():
///
///     file:line:col: error: node 'det' (plugin 'sim_ssd'): parameter 'score': expected a
///     number in [0, 1], got 3
///
/// Loaders collect all of them before failing.
///
/// \code
///   diags.add(mcdt::Diagnostic::error(mark)
///                 .for_node("det", "sim_ssd")
///                 .about("parameter 'score'")
///                 .expecting("a number in [0, 1]")
///                 .but_got("3"));
/// \endcode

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

/// One error or warning. Every part but the mark and severity is optional; message()
/// joins the parts that are set in a fixed order:
///
///     <subject>: <problem>, expected <expected>, got <got>; did you mean '<suggestion>'?
///     <known_label>: <known...>. <note>; <fix>
struct Diagnostic {
  enum class Severity { kError, kWarning };
  Severity severity = Severity::kError;
  SourceMark mark;
  std::string node;        ///< node name, when the error concerns one
  std::string plugin;      ///< node type, when known
  std::string subject;     ///< what it is about: "parameter 'gain'", "input 'in': policy"
  std::string problem;     ///< what is wrong, when more than expected/got: "unknown key 'prams' in node 'a'"
  std::string expected;    ///< "a number in [0, 1]"
  std::string got;         ///< "3", "a string \"fast\""
  std::string suggestion;  ///< the closest known name, shown as "did you mean"
  std::string known_label;          ///< "Known node types"; with `known` empty it lists "none"
  std::vector<std::string> known;   ///< the names that would have been accepted
  std::string note;        ///< one more sentence ("It may come from a library that was refused: ...")
  std::string fix;         ///< how to fix it ("add it under `params:`")

  static Diagnostic error(SourceMark mark);
  static Diagnostic warning(SourceMark mark);

  Diagnostic& for_node(std::string name, std::string type = {});
  Diagnostic& about(std::string what);
  Diagnostic& saying(std::string what_is_wrong);
  Diagnostic& expecting(std::string what);
  Diagnostic& but_got(std::string what);
  /// Sets `suggestion` to the candidate closest to `word` (see did_you_mean), if any.
  Diagnostic& suggest(const std::string& word, const std::vector<std::string>& candidates);
  Diagnostic& listing(std::string label, std::vector<std::string> names);
  Diagnostic& with_note(std::string sentence);
  Diagnostic& with_fix(std::string how);

  std::string message() const;  ///< the parts after "node '...': "
  std::string str() const;      ///< "file:line:col: error: node 'n' (plugin 'p'): <message>"
};

class Diagnostics {
 public:
  void add(Diagnostic d);
  /// A diagnostic whose whole text is `message` (its `problem`).
  void error(SourceMark mark, std::string message, std::string node = {}, std::string plugin = {});
  void warning(SourceMark mark, std::string message, std::string node = {}, std::string plugin = {});
  bool has_errors() const;
  std::size_t error_count() const;
  /// str() of the first error, or "" when there is none.
  std::string first_error() const;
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

/// "; did you mean 'x'?" when a candidate is close, "" otherwise: ready to append to a
/// Status message (Diagnostic has its own `suggestion`).
std::string did_you_mean_hint(const std::string& word, const std::vector<std::string>& candidates);

/// "a, b, c": the candidates listed in an error message.
std::string join_list(const std::vector<std::string>& items, const std::string& separator = ", ");

}  // namespace mcdt
