#pragma once
// A one-line progress display with the time left, for long commands (mcdt eval, long
// mcdt runs). It draws only on a terminal: piped or redirected output stays quiet.

#include <chrono>
#include <string>

namespace mcdt {
class Engine;
}

namespace mcdt::cli {

/// "12 s", "3 min 05 s", "1 h 02 min".
std::string duration_text(double seconds);

/// "[#######.......] 12/40 runs | 34 s | ~1 min 20 s left": the time left extrapolated
/// from the rate so far (nothing until something is done).
std::string progress_text(double done, double total, const std::string& what, double elapsed_s);

class ProgressLine {
 public:
  /// `enabled`: normally isatty(stderr).
  explicit ProgressLine(bool enabled);
  /// Redraws the line (done of total, e.g. simulated seconds or runs).
  void update(double done, double total, const std::string& what);
  /// Draws `text` as the line (no bar, no estimate).
  void show(const std::string& text);
  /// Clears the line, if one was drawn.
  void finish();
  bool enabled() const { return enabled_; }

 private:
  bool enabled_, drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

/// `mcdt run`: simulated seconds of the run's duration, with the speed-up; without a
/// duration (realtime until stopped), simulated and wall time only. Nothing when the
/// line is disabled.
void show_run_progress(Engine& engine, ProgressLine& line);

}  // namespace mcdt::cli
