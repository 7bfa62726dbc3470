#include "engine/support.hpp"

#include <cmath>

namespace mcdt::engine_detail {

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t node_seed(std::uint64_t run_seed, const std::string& node_name) {
  unsigned char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<unsigned char>(run_seed >> (8 * i));
  std::uint64_t h = fnv1a64(bytes, sizeof bytes);
  return fnv1a64(node_name.data(), node_name.size(), h);
}

TimeNs tick_time(TimeNs offset, double hz, std::uint64_t k) {
  long double t = static_cast<long double>(k) * 1e9L / static_cast<long double>(hz);
  return offset + static_cast<TimeNs>(std::llround(t));
}

TypeId TypeId::parse(const std::string& id) {
  TypeId t;
  t.id = id;
  auto slash = id.rfind('/');
  if (slash == std::string::npos) {
    t.name = id;
    return t;
  }
  t.name = id.substr(0, slash);
  try {
    t.version = std::stoi(id.substr(slash + 1));
  } catch (...) {
    t.version = 0;
  }
  return t;
}

}  // namespace mcdt::engine_detail
