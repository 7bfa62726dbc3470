#include "bridge_stats.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/core.h>

namespace mcdt::transport::dds {

std::uint64_t BridgeStats::rejected_total() const {
  std::uint64_t n = 0;
  for (auto r : rejected) n += r;
  return n;
}

void BridgeStats::add_latency(double ms) {
  if (latency_ms.size() < 200000) latency_ms.push_back(ms);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  const std::size_t k = std::min(v.size() - 1, rank == 0 ? 0 : rank - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string BridgeStats::json() const {
  std::string rej;
  for (std::size_t i = 0; i < rejected.size(); ++i)
    rej += fmt::format("{}\"{}\": {}", i ? ", " : "", to_string(static_cast<RejectReason>(i)), rejected[i]);
  auto num = [](double x) { return std::isfinite(x) ? fmt::format("{:.4f}", x) : std::string("null"); };
  return fmt::format(
      "{{\"published\": {}, \"publish_errors\": {}, \"accepted\": {}, \"lost_by_fault_model\": {}, "
      "\"rejected_total\": {}, \"rejected\": {{{}}}, \"first_accept_s\": {:.4f}, \"first_accept_unix_s\": {:.4f}, "
      "\"latency_ms\": {{\"n\": {}, \"p50\": {}, \"p99\": {}}}}}\n",
      published, publish_errors, accepted, lost_by_fault_model, rejected_total(), rej, first_accept_s, first_accept_unix_s, latency_ms.size(),
      num(quantile(latency_ms, 0.5)), num(quantile(latency_ms, 0.99)));
}

std::string BridgeStats::summary() const {
  std::string rej;
  for (std::size_t i = 0; i < rejected.size(); ++i)
    if (rejected[i]) rej += fmt::format("{}{} {}", rej.empty() ? "" : ", ", to_string(static_cast<RejectReason>(i)), rejected[i]);
  return fmt::format("published {}, accepted {}, rejected {}{}, lost by the fault model {}", published, accepted,
                     rejected_total(), rej.empty() ? "" : " (" + rej + ")", lost_by_fault_model);
}

Status write_text_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.close();
  if (!f) return InvalidArgument("cannot write " + path);
  return OkStatus();
}

}  // namespace mcdt::transport::dds
