#include "report_sections.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

namespace mcdt::eval::report {

namespace {

struct Spread {
  double mean = 0, stddev = 0;
  int n = 0;
};

Spread spread(const std::vector<double>& v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  if (s.n > 1) {
    double q = 0;
    for (double x : v) q += (x - s.mean) * (x - s.mean);
    s.stddev = std::sqrt(q / (s.n - 1));
  }
  return s;
}

std::string fmt(const Spread& s, int precision = 3) {
  if (s.n == 0) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f", precision, s.mean, precision, s.stddev);
  return buf;
}

/// Mean ± sd over the seeds of one scenario and dataset.
struct DatasetFigures {
  std::vector<double> m2, m3, t2, t3, nees, band;
  std::map<std::string, std::vector<double>> nnd;
  int failed = 0;
  std::string first_error;
};

DatasetFigures collect(const std::vector<RunOutcome>& runs, const std::string& scenario, const std::string& dataset) {
  DatasetFigures f;
  for (const auto& r : runs) {
    if (r.scenario != scenario || r.dataset != dataset) continue;
    if (!r.status.ok()) {
      if (f.first_error.empty()) f.first_error = r.status.message();
      ++f.failed;
      continue;
    }
    f.m2.push_back(r.mse_2d), f.m3.push_back(r.mse_3d), f.t2.push_back(r.mse_2d_truth), f.t3.push_back(r.mse_3d_truth);
    f.nees.push_back(r.nees), f.band.push_back(100.0 * r.nees_in_band);
    for (const auto& rb : r.robots) f.nnd[rb.robot].push_back(rb.nnd());
  }
  return f;
}

std::vector<std::string> dataset_row(const EvaluationSpec& eval, const std::string& scenario,
                                     const std::string& dataset, const DatasetFigures& f) {
  std::string nnd_text, paper_nnd, paper2 = "-", paper3 = "-";
  for (const auto& [robot, v] : f.nnd) nnd_text += (nnd_text.empty() ? "" : ", ") + robot + " " + fmt(spread(v), 1);
  auto ps = eval.paper.find(scenario);
  if (ps != eval.paper.end()) {
    auto pr = ps->second.find(dataset);
    if (pr != ps->second.end()) {
      paper2 = fixed(pr->second.mse_2d), paper3 = fixed(pr->second.mse_3d);
      for (const auto& n : pr->second.nnd) paper_nnd += (paper_nnd.empty() ? "" : ", ") + (n ? fixed(*n, 1) : "-");
    }
  }
  return {dataset,
          fmt(spread(f.m2)),
          fmt(spread(f.m3)),
          paper2,
          paper3,
          nnd_text.empty() ? "-" : nnd_text,
          paper_nnd.empty() ? "-" : paper_nnd,
          fmt(spread(f.t2)),
          fmt(spread(f.t3)),
          fmt(spread(f.nees), 2),
          fmt(spread(f.band), 1) + " %",
          std::to_string(f.failed)};
}

}  // namespace

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return o;
}

std::string fixed(double v, int precision) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

std::string summary_text(const EvaluationSpec& eval, std::size_t runs) {
  return std::to_string(runs) + " runs: " + std::to_string(eval.scenarios.size()) + " scenarios x " +
         std::to_string(eval.datasets.size()) + " datasets x " + std::to_string(eval.seeds) + " seeds (from " +
         std::to_string(eval.first_seed) + "), " + fixed(eval.duration_s, 0) +
         " s simulated each. Mean ± standard deviation over seeds. MSE in m², against the paper's reference "
         "(mean point / fitted square) and against the simulator's truth. NND in %. NEES: mean position NEES "
         "(3 = consistent) and the share of samples in the two-sided 95 % chi²(3) band.";
}

std::vector<ScenarioSection> build_sections(const EvaluationSpec& eval, const std::vector<RunOutcome>& runs) {
  std::vector<ScenarioSection> out;
  for (const auto& sc : eval.scenarios) {
    ScenarioSection s;
    s.name = sc.name;
    s.reference = sc.reference == Reference::kSquare ? "fitted square" : "mean point";
    s.table.header = {"dataset", "MSE 2D", "MSE 3D", "paper 2D", "paper 3D", "NND", "paper NND",
                      "MSE 2D truth", "MSE 3D truth", "NEES", "in band", "failed"};
    s.error = {"Error over time, " + sc.name + " (seed " + std::to_string(eval.first_seed) +
                   ", first evaluated robot), distance to the paper's reference",
               "time (s)", "3D error (m)", {}};
    s.error_truth = {"Error over time, " + sc.name + ", distance to the truth", "time (s)", "3D error (m)", {}};
    for (const auto& ds : eval.datasets) {
      const DatasetFigures f = collect(runs, sc.name, ds.name);
      s.table.rows.push_back(dataset_row(eval, sc.name, ds.name, f));
      if (!f.first_error.empty()) s.failures.push_back(ds.name + ": first failure: " + f.first_error);
      for (const auto& r : runs)
        if (r.scenario == sc.name && r.dataset == ds.name && r.seed == eval.first_seed && r.status.ok()) {
          s.error.series.push_back({ds.name, r.time, r.error_3d_reference});
          s.error_truth.series.push_back({ds.name, r.time, r.error_3d_truth});
        }
    }
    s.plot_file = "plots/error_" + slug(sc.name) + ".svg";
    s.plot_truth_file = "plots/error_" + slug(sc.name) + "_truth.svg";
    out.push_back(std::move(s));
  }
  return out;
}

Table run_table(const RunOutcome& r) {
  Table t;
  t.header = {"status", "samples", "MSE 2D", "MSE 3D", "MSE 2D truth", "MSE 3D truth", "NEES", "in band", "NND",
              "wall (s)"};
  std::string nnd;
  for (const auto& rb : r.robots) nnd += (nnd.empty() ? "" : ", ") + rb.robot + " " + fixed(rb.nnd(), 1);
  t.rows.push_back({r.status.ok() ? "ok" : "failed: " + r.status.message(), std::to_string(r.samples),
                    fixed(r.mse_2d), fixed(r.mse_3d), fixed(r.mse_2d_truth), fixed(r.mse_3d_truth), fixed(r.nees, 2),
                    fixed(100.0 * r.nees_in_band, 1) + " %", nnd.empty() ? "-" : nnd, fixed(r.wall_seconds, 1)});
  return t;
}

std::string map_file(const RunOutcome& r) {
  return "maps/" + slug(r.scenario) + "_" + slug(r.dataset) + "_seed" + std::to_string(r.seed) + ".svg";
}

std::string separation_file(const RunOutcome& r) {
  return "maps/" + slug(r.scenario) + "_seed" + std::to_string(r.seed) + "_separation.svg";
}

}  // namespace mcdt::eval::report
