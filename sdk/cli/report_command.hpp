#pragma once
// `mcdt run FILE --report DIR`: top-down maps of a simulated fleet run (one per robot's
// fused estimate) and the drones' angular separation, as SVG files in DIR.

#include <memory>
#include <string>

#include <mcdt/engine.hpp>
#include <mcdt/eval/run_recorder.hpp>

namespace mcdt::cli {

class RunReport {
 public:
  /// Subscribes to the fleet's truth (world/sim.truth) and every robot's tracker.track;
  /// an error naming the port when the file has none (not a simulated fleet).
  static Result<std::unique_ptr<RunReport>> attach(Engine& engine, const std::string& dir);
  /// Writes DIR/map_<robot>.svg and DIR/separation.svg; prints their names.
  Status write() const;

 private:
  std::string dir_;
  std::vector<std::string> robots_;
  eval::RunRecorder recorder_;
};

}  // namespace mcdt::cli
