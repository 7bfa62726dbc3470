#pragma once
/// \file
/// Status and Result: how every fallible SDK call reports failure.
///
/// Exceptions never cross the plugin boundary; errors travel as a Status carrying a
/// code, a human message (what failed, where, and the likely fix) and optionally the
/// node and stamp they concern.
///
/// \code
///   mcdt::Result<double> parse(const std::string& s);
///   auto r = parse("1.5");
///   if (!r) return r.status();
///   double v = *r;
/// \endcode

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace mcdt {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,    ///< bad input: NaN, out of range, wrong type, malformed data
  kNotFound,           ///< a file, plugin, node or port does not exist
  kFailedPrecondition, ///< called in the wrong state (e.g. process() before open())
  kOutOfRange,         ///< a value or time outside what is supported (e.g. too old)
  kUnavailable,        ///< a resource is busy or temporarily absent
  kIncompatible,       ///< plugin ABI / SDK version / toolchain mismatch
  kInternal,           ///< a bug or an exception caught at a boundary
};

const char* to_string(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  explicit operator bool() const { return ok(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  /// "INVALID_ARGUMENT: message" (or "OK").
  std::string to_string() const;

  /// Returns a copy whose message is prefixed with `context: `.
  Status with_context(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status OkStatus() { return {}; }
inline Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status FailedPrecondition(std::string m) { return {StatusCode::kFailedPrecondition, std::move(m)}; }
inline Status OutOfRange(std::string m) { return {StatusCode::kOutOfRange, std::move(m)}; }
inline Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status Incompatible(std::string m) { return {StatusCode::kIncompatible, std::move(m)}; }
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

/// A value or the Status saying why there is none.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}                     // NOLINT(implicit)
  Result(Status status) : v_(std::move(status)) {}              // NOLINT(implicit)

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }

  /// The error; OkStatus() when a value is held.
  Status status() const { return ok() ? OkStatus() : std::get<Status>(v_); }

  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace mcdt

/// Returns early from the enclosing function when `expr` yields a failed Status.
#define MCDT_RETURN_IF_ERROR(expr)              \
  do {                                          \
    ::mcdt::Status _mcdt_st = (expr);           \
    if (!_mcdt_st.ok()) return _mcdt_st;        \
  } while (0)
