#pragma once
/// \file
/// What a DDS bridge counts: samples published, accepted, rejected (by reason), lost or
/// delayed by the fault model, and the publish-to-receive latency.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <mcdt/status.hpp>

#include "wire_codec.hpp"

namespace mcdt::transport::dds {

struct BridgeStats {
  std::uint64_t published = 0;
  std::uint64_t publish_errors = 0;
  std::uint64_t accepted = 0;  ///< decoded and passed on (before the fault model)
  std::uint64_t lost_by_fault_model = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(RejectReason::kCount)> rejected{};
  double first_accept_s = -1;  ///< from open() to the first accepted sample (-1: none yet)
  double first_accept_unix_s = -1;  ///< when that was, UNIX time
  std::vector<double> latency_ms;  ///< publish (sender's clock) to take (ours), per accepted sample

  void reject(RejectReason r) { ++rejected[static_cast<std::size_t>(r)]; }
  std::uint64_t rejected_total() const;
  void add_latency(double ms);  ///< keeps the first 200000
  /// {"published": .., "accepted": .., "rejected": {"malformed": .., ...}, "latency_ms": {"p50": ..}}
  std::string json() const;
  /// "published 120, accepted 118, rejected 2 (malformed 1, oversized 1), lost 0"
  std::string summary() const;
};

/// The q-quantile (0..1) of `v` by the nearest-rank method; NaN when empty.
double quantile(std::vector<double> v, double q);

Status write_text_file(const std::string& path, const std::string& text);

}  // namespace mcdt::transport::dds
