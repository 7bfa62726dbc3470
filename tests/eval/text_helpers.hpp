#pragma once
// Reading generated files in the report tests.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mcdt::eval::fixture {

/// How often `what` occurs in `s`.
inline std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

/// The whole file ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace mcdt::eval::fixture
