// Diagnostics: configuration errors with their place in the file.
#include "mcdt/diagnostics.hpp"

#include <algorithm>
#include <cctype>

namespace mcdt {

std::string SourceMark::str() const {
  std::string out = file;
  if (line > 0) {
    if (!out.empty()) out += ':';
    out += std::to_string(line);
    if (column > 0) out += ':' + std::to_string(column);
  }
  return out;
}

Diagnostic Diagnostic::error(SourceMark mark) {
  Diagnostic d;
  d.mark = std::move(mark);
  return d;
}

Diagnostic Diagnostic::warning(SourceMark mark) {
  Diagnostic d = error(std::move(mark));
  d.severity = Severity::kWarning;
  return d;
}

Diagnostic& Diagnostic::for_node(std::string name, std::string type) {
  node = std::move(name);
  plugin = std::move(type);
  return *this;
}
Diagnostic& Diagnostic::about(std::string what) {
  subject = std::move(what);
  return *this;
}
Diagnostic& Diagnostic::saying(std::string what_is_wrong) {
  problem = std::move(what_is_wrong);
  return *this;
}
Diagnostic& Diagnostic::expecting(std::string what) {
  expected = std::move(what);
  return *this;
}
Diagnostic& Diagnostic::but_got(std::string what) {
  got = std::move(what);
  return *this;
}
Diagnostic& Diagnostic::suggest(const std::string& word, const std::vector<std::string>& candidates) {
  suggestion = did_you_mean(word, candidates);
  return *this;
}
Diagnostic& Diagnostic::listing(std::string label, std::vector<std::string> names) {
  known_label = std::move(label);
  known = std::move(names);
  return *this;
}
Diagnostic& Diagnostic::with_note(std::string sentence) {
  note = std::move(sentence);
  return *this;
}
Diagnostic& Diagnostic::with_fix(std::string how) {
  fix = std::move(how);
  return *this;
}

std::string Diagnostic::message() const {
  std::string out = subject;
  auto then = [&out](const char* separator, const std::string& part) {
    if (!out.empty()) out += separator;
    out += part;
  };
  if (!problem.empty()) then(": ", problem);
  if (!expected.empty()) then(problem.empty() ? ": " : ", ", "expected " + expected);
  if (!got.empty()) then(", ", "got " + got);
  if (!suggestion.empty()) out += "; did you mean '" + suggestion + "'?";
  // A sentence follows a question mark with a space, anything else with a full stop.
  auto sentence = [&](const std::string& text) {
    then(!out.empty() && out.back() == '?' ? " " : ". ", text);
  };
  if (!known_label.empty()) sentence(known_label + ": " + (known.empty() ? std::string("none") : join_list(known)));
  if (!note.empty()) sentence(note);
  if (!fix.empty()) then("; ", fix);
  return out;
}

std::string Diagnostic::str() const {
  std::string out;
  const std::string where = mark.str();
  if (!where.empty()) out += where + ": ";
  out += severity == Severity::kError ? "error: " : "warning: ";
  if (!node.empty()) {
    out += "node '" + node + "'";
    if (!plugin.empty()) out += " (plugin '" + plugin + "')";
    out += ": ";
  } else if (!plugin.empty()) {
    out += "plugin '" + plugin + "': ";
  }
  out += message();
  return out;
}

void Diagnostics::add(Diagnostic d) { items_.push_back(std::move(d)); }

void Diagnostics::error(SourceMark mark, std::string message, std::string node, std::string plugin) {
  add(Diagnostic::error(std::move(mark)).for_node(std::move(node), std::move(plugin)).saying(std::move(message)));
}

void Diagnostics::warning(SourceMark mark, std::string message, std::string node, std::string plugin) {
  add(Diagnostic::warning(std::move(mark)).for_node(std::move(node), std::move(plugin)).saying(std::move(message)));
}

bool Diagnostics::has_errors() const { return error_count() > 0; }

std::size_t Diagnostics::error_count() const {
  return static_cast<std::size_t>(std::count_if(
      items_.begin(), items_.end(), [](const Diagnostic& d) { return d.severity == Diagnostic::Severity::kError; }));
}

std::string Diagnostics::first_error() const {
  for (const auto& d : items_)
    if (d.severity == Diagnostic::Severity::kError) return d.str();
  return {};
}

void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

std::string Diagnostics::str() const {
  std::string out;
  for (const auto& d : items_) out += d.str() + "\n";
  return out;
}

namespace {

std::string lower(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.empty()) return {};
  const std::string w = lower(word);
  // Allowed distance grows with the word: 1 for short words, up to a third of the length.
  const std::size_t limit = std::max<std::size_t>(1, std::min<std::size_t>(3, (w.size() + 2) / 3));
  std::string best;
  std::size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    if (c == word) continue;
    const std::string lc = lower(c);
    std::size_t dist = edit_distance(w, lc);
    if (lc == w) dist = 0;  // differs only by case
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  if (!best.empty()) return best;
  // A prefix or suffix of a longer candidate ("det" for "detector") is a good guess too.
  if (w.size() >= 3) {
    for (const auto& c : candidates) {
      const std::string lc = lower(c);
      if (lc.size() > w.size() && (lc.compare(0, w.size(), w) == 0)) return c;
    }
  }
  return {};
}

std::string did_you_mean_hint(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string s = did_you_mean(word, candidates);
  return s.empty() ? std::string() : "; did you mean '" + s + "'?";
}

std::string join_list(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

}  // namespace mcdt
