#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "mcdt/eval/experiment.hpp"
#include "mcdt/eval/map_plot.hpp"
#include "report_sections.hpp"

namespace fs = std::filesystem;

namespace mcdt::eval {

namespace {

Status write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) return Unavailable("cannot write " + path.string());
  return OkStatus();
}

Status write_csv(const std::vector<RunOutcome>& runs, const fs::path& path) {
  std::ostringstream csv;
  csv << "scenario,dataset,seed,status,samples,mse_2d,mse_3d,mse_2d_truth,mse_3d_truth,nees,nees_in_band,"
         "robot,nnd_percent,attempts,positives,wall_s\n";
  for (const auto& r : runs)
    for (const auto& rb : r.robots)
      csv << r.scenario << ',' << r.dataset << ',' << r.seed << ',' << (r.status.ok() ? "ok" : "failed") << ','
          << r.samples << ',' << r.mse_2d << ',' << r.mse_3d << ',' << r.mse_2d_truth << ',' << r.mse_3d_truth << ','
          << r.nees << ',' << r.nees_in_band << ',' << rb.robot << ',' << rb.nnd() << ',' << rb.attempts << ','
          << rb.positives << ',' << r.wall_seconds << '\n';
  return write_file(path, csv.str());
}

std::string markdown_table(const report::Table& t) {
  std::string md = "|";
  for (const auto& h : t.header) md += " " + h + " |";
  md += "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& row : t.rows) {
    md += "|";
    for (const auto& c : row) md += " " + c + " |";
    md += "\n";
  }
  return md;
}

/// Per run a top-down map; per scenario and seed the drones' angular separation.
Status write_maps(const std::vector<RunOutcome>& runs, const fs::path& out) {
  std::set<std::string> separations;
  for (const auto& r : runs) {
    if (r.trace.truth.empty()) continue;  // failed before it ran
    const std::string title = r.scenario + " / " + r.dataset + " / seed " + std::to_string(r.seed);
    MCDT_RETURN_IF_ERROR(write_file(out / report::map_file(r), top_down_map_svg(r.trace, title)));
    if (separations.insert(report::separation_file(r)).second)
      MCDT_RETURN_IF_ERROR(write_file(
          out / report::separation_file(r),
          angular_separation_plot(r.trace, "Drones' angular separation, " + r.scenario + " / seed " +
                                               std::to_string(r.seed) + " (" + r.dataset + " flight)")
              .to_svg()));
  }
  return OkStatus();
}

}  // namespace

Status write_report(const EvaluationSpec& eval, const std::vector<RunOutcome>& runs, const std::string& out_dir) {
  const fs::path out(out_dir);
  std::error_code ec;
  for (const char* sub : {"plots", "maps"}) {
    fs::create_directories(out / sub, ec);
    if (ec) return Unavailable("cannot create " + (out / sub).string() + ": " + ec.message());
  }
  MCDT_RETURN_IF_ERROR(write_csv(runs, out / "results.csv"));
  const auto sections = report::build_sections(eval, runs);
  std::string md = "# Results: " + eval.name + "\n\n" + report::summary_text(eval, runs.size()) + "\n\n";
  for (const auto& s : sections) {
    md += "## " + s.name + " (" + s.reference + ")\n\n" + markdown_table(s.table);
    for (const auto& f : s.failures) md += "\n> " + f + "\n\n";
    MCDT_RETURN_IF_ERROR(write_file(out / s.plot_file, s.error.to_svg()));
    MCDT_RETURN_IF_ERROR(write_file(out / s.plot_truth_file, s.error_truth.to_svg()));
    md += "\n![" + s.name + "](" + s.plot_file + ")\n\n![" + s.name + " truth](" + s.plot_truth_file + ")\n\n";
  }
  md += "Top-down maps of every run: `maps/`; everything in one page: `index.html`.\n";
  MCDT_RETURN_IF_ERROR(write_file(out / "results.md", md));
  MCDT_RETURN_IF_ERROR(write_maps(runs, out));
  return report::write_html(eval, runs, sections, out_dir);
}

}  // namespace mcdt::eval
