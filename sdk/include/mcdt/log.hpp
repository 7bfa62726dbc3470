#pragma once
/// \file
/// Logging for the SDK and plugins: one sink for everything, with levels, so a run's
/// summaries can be turned up (`mcdt -v`) or down (`mcdt -q`, long evaluations) in one
/// place. Routed to spdlog's default logger inside libmcdt.
///
/// \code
///   mcdt::logf(mcdt::LogLevel::kInfo, "%s: %llu frames", name.c_str(), (unsigned long long)n);
/// \endcode

#include <string>

namespace mcdt {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

/// Logs one message (a trailing newline is dropped).
void log(LogLevel level, const std::string& message);

/// printf-style log().
void logf(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

/// Messages below `level` are dropped. The CLI sets it from -v / -q (default: warnings).
void set_log_level(LogLevel level);

}  // namespace mcdt
