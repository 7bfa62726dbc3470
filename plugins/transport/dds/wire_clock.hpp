#pragma once
/// \file
/// Stamps on the wire are system-clock (UNIX) nanoseconds: the one clock every process
/// of a team shares (on one host exactly; across hosts as well as NTP/PTP/GPS keep it,
/// docs/distributed.md). Inside a process, realtime stamps are steady-clock time, so a
/// bridge converts at both ends with the offset between the two clocks read at that moment.

#include <chrono>
#include <cstdint>

#include <mcdt/stamp.hpp>

namespace mcdt::transport::dds {

/// system_clock - steady_clock, ns, read now.
inline std::int64_t unix_minus_steady_ns() {
  const auto sys = std::chrono::system_clock::now().time_since_epoch();
  const auto steady = std::chrono::steady_clock::now().time_since_epoch();
  return std::chrono::duration_cast<std::chrono::nanoseconds>(sys - steady).count();
}

inline std::int64_t unix_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// `offset` is unix_minus_steady_ns(); `skew_ns` a deliberate clock error (fault injection).
inline std::int64_t to_unix(TimeNs steady, std::int64_t offset, std::int64_t skew_ns = 0) {
  return steady + offset + skew_ns;
}
inline TimeNs from_unix(std::int64_t unix_ns, std::int64_t offset) { return unix_ns - offset; }

}  // namespace mcdt::transport::dds
