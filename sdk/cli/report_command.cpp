#include "report_command.hpp"

#include <filesystem>
#include <fstream>

#include <fmt/core.h>

#include <mcdt/eval/map_plot.hpp>

namespace fs = std::filesystem;

namespace mcdt::cli {

Result<std::unique_ptr<RunReport>> RunReport::attach(Engine& engine, const std::string& dir) {
  auto report = std::unique_ptr<RunReport>(new RunReport());
  report->dir_ = dir;
  report->robots_ = eval::robot_names(engine);
  if (report->robots_.empty()) return InvalidArgument("--report: the file has no robots (a fleet file is needed)");
  if (Status st = report->recorder_.attach(engine, report->robots_, {}); !st.ok())
    return InvalidArgument("--report needs a simulated fleet: " + st.message());
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return InvalidArgument("--report: cannot create " + dir + ": " + ec.message());
  return report;
}

Status RunReport::write() const {
  auto save = [&](const std::string& name, const std::string& svg) {
    const fs::path file = fs::path(dir_) / name;
    std::ofstream(file) << svg;
    if (!fs::exists(file)) return Unavailable("cannot write " + file.string());
    fmt::print(stderr, "[mcdt] wrote {}\n", file.string());
    return OkStatus();
  };
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    eval::RunTrace trace = recorder_.trace(int(i));
    // No paper reference for a plain run: the map shows truth and estimates only.
    trace.reference_center = Eigen::Vector2d::Constant(std::nan(""));
    MCDT_RETURN_IF_ERROR(save("map_" + robots_[i] + ".svg", eval::top_down_map_svg(trace, robots_[i] + "'s estimate")));
  }
  return save("separation.svg",
              eval::angular_separation_plot(recorder_.trace(-1), "Drones' angular separation around the person").to_svg());
}

}  // namespace mcdt::cli
