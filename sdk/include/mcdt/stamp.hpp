#pragma once
/// \file
/// Stamp: when a piece of data was captured, in which order, on which robot.

#include <cstdint>

namespace mcdt {

/// Time in nanoseconds. In deterministic mode it is simulated time since the start of
/// the run; in realtime mode it is std::chrono::steady_clock time.
using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;
inline constexpr double seconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }
inline constexpr TimeNs from_seconds(double s) { return static_cast<TimeNs>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }
inline constexpr TimeNs from_millis(double ms) { return from_seconds(ms * 1e-3); }

/// Every packet carries the stamp of the input it came from, so a late detection is
/// matched to its frame by capture time, not by arrival time.
struct Stamp {
  TimeNs capture_time = 0;    ///< when the sensor data behind this packet was captured
  std::uint64_t sequence = 0; ///< per-source counter, increasing
  std::uint32_t robot_id = 0; ///< the robot whose sensor produced it (0 = none/world)

  friend bool operator==(const Stamp& a, const Stamp& b) {
    return a.capture_time == b.capture_time && a.sequence == b.sequence && a.robot_id == b.robot_id;
  }
  friend bool operator!=(const Stamp& a, const Stamp& b) { return !(a == b); }
};

}  // namespace mcdt
