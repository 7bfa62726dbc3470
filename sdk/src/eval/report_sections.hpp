#pragma once
// The evaluation report's content, built once and written as Markdown (report.cpp) and
// HTML (report_html.cpp).

#include <string>
#include <vector>

#include "mcdt/eval/experiment.hpp"
#include "mcdt/eval/svg_plot.hpp"

namespace mcdt::eval::report {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// One scenario: its table (a row per dataset, mean ± sd over seeds beside the paper's),
/// the failures, and the error-over-time plots of the first seed.
struct ScenarioSection {
  std::string name, reference;  ///< reference: "fitted square" / "mean point"
  Table table;
  std::vector<std::string> failures;  ///< "<dataset>: first failure: ..."
  LinePlot error, error_truth;
  std::string plot_file, plot_truth_file;  ///< relative to the output folder
};

std::vector<ScenarioSection> build_sections(const EvaluationSpec& eval, const std::vector<RunOutcome>& runs);

/// The table of one run's own figures (the drill-down).
Table run_table(const RunOutcome& run);

/// The intro paragraph: runs, seeds, duration, what the columns mean.
std::string summary_text(const EvaluationSpec& eval, std::size_t runs);

/// Relative file names of a run's map and of a scenario/seed's angular separation plot.
std::string map_file(const RunOutcome& run);
std::string separation_file(const RunOutcome& run);
/// Where a run's video_writer nodes write PNGs during `mcdt eval` (run_all's frames_dir).
std::string frames_folder(const std::string& scenario, const std::string& dataset, std::uint64_t seed);

std::string slug(const std::string& s);
std::string fixed(double v, int precision = 3);

/// Writes index.html: the tables, every plot inline (data: URIs), per-run drill-down and
/// the configuration. Reads the SVGs already written under `out_dir`.
Status write_html(const EvaluationSpec& eval, const std::vector<RunOutcome>& runs,
                  const std::vector<ScenarioSection>& sections, const std::string& out_dir);

}  // namespace mcdt::eval::report
