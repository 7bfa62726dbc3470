#include "progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/core.h>

#include <mcdt/engine.hpp>

namespace mcdt::cli {

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t < 60) return fmt::format("{} s", t);
  if (t < 3600) return fmt::format("{} min {:02} s", t / 60, t % 60);
  return fmt::format("{} h {:02} min", t / 3600, (t % 3600) / 60);
}

std::string progress_text(double done, double total, const std::string& what, double elapsed_s) {
  constexpr int kWidth = 24;
  const double share = total > 0 ? std::clamp(done / total, 0.0, 1.0) : 0.0;
  const int filled = int(std::lround(share * kWidth));
  std::string line = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] " +
                     fmt::format("{:g}/{:g} {} | {}", done, total, what, duration_text(elapsed_s));
  if (done > 0 && total > done) line += " | ~" + duration_text(elapsed_s * (total - done) / done) + " left";
  return line;
}

ProgressLine::ProgressLine(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

void ProgressLine::update(double done, double total, const std::string& what) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  show(progress_text(done, total, what, elapsed));
}

void ProgressLine::show(const std::string& text) {
  if (!enabled_) return;
  fmt::print(stderr, "\r\033[K{}", text);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressLine::finish() {
  if (drawn_) fmt::print(stderr, "\r\033[K");
  drawn_ = false;
}

void show_run_progress(Engine& engine, ProgressLine& line) {
  if (!line.enabled()) return;
  engine.set_progress_callback(
      [&line](const Progress& p) {
        const double sim = seconds(p.now);
        const double speed = p.wall_seconds > 0 ? sim / p.wall_seconds : 0.0;
        if (p.duration)
          line.update(std::round(sim * 10) / 10, seconds(*p.duration), fmt::format("s simulated (x{:.1f})", speed));
        else
          line.show(fmt::format("[mcdt] sim {:.2f} s | wall {:.1f} s | x{:.1f}", sim, p.wall_seconds, speed));
      },
      0.5);
}

}  // namespace mcdt::cli
