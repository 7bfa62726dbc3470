#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "mcdt/eval/experiment.hpp"
#include "mcdt/eval/svg_plot.hpp"

namespace fs = std::filesystem;

namespace mcdt::eval {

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

std::string fmt(double v, int precision = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return o;
}

std::string optional_text(const std::optional<double>& v) { return v ? fmt(*v) : std::string(); }

/// The median of the values, "never" ones (nullopt) counted as larger than all.
std::string median_text(std::vector<std::optional<double>> v) {
  if (v.empty()) return "n/a";
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a && (!b || *a < *b); });
  const auto& m = v[(v.size() - 1) / 2];
  return m ? fmt(*m, 2) : "never";
}

std::string max_text(const std::vector<std::optional<double>>& v) {
  if (v.empty()) return "n/a";
  double m = 0;
  for (const auto& x : v) {
    if (!x) return "never";
    m = std::max(m, *x);
  }
  return fmt(m, 2);
}

/// One row per dataset: the robustness figures over seeds and evaluated robots.
void track_life_table(std::ostringstream& md, const EvaluationSpec& eval, const ScenarioSpec& sc,
                      const std::vector<RunOutcome>& runs) {
  md << "Track life (per robot and seed; lost: NND < 20 %, RMS 3D > 5 m or never confirmed; false: a confirmed "
        "track whose median 3D error over its life is > 2 m):\n\n| dataset | robot-runs | lost | first confirmed (s), median / max | "
        "confirmations | deletions | false tracks | search (s) |"
     << (sc.reacquire_after_s ? " re-acquired (s), median / max | <= 2 s |" : "") << "\n|---|---|---|---|---|---|---|---|"
     << (sc.reacquire_after_s ? "---|---|" : "") << "\n";
  for (const auto& ds : eval.datasets) {
    std::vector<std::optional<double>> first, reacq;
    std::vector<double> confirmations, deletions, search;
    std::uint64_t lost = 0, false_tracks = 0, within = 0, n = 0;
    for (const auto& r : runs) {
      if (r.scenario != sc.name || r.dataset != ds.name) continue;
      for (const auto& rb : r.robots) {
        ++n;
        lost += (rb.lost() || !r.status.ok()) ? 1 : 0;
        first.push_back(rb.events.first_confirmed_s);
        reacq.push_back(rb.events.reacquired_s);
        within += rb.events.reacquired_s && *rb.events.reacquired_s <= 2.0 ? 1 : 0;
        confirmations.push_back(double(rb.events.confirmations));
        deletions.push_back(double(rb.events.deletions));
        search.push_back(rb.events.search_s);
        false_tracks += rb.events.false_tracks;
      }
    }
    md << "| " << ds.name << " | " << n << " | " << lost << " | " << median_text(first) << " / " << max_text(first)
       << " | " << fmt(spread(confirmations), 2) << " | " << fmt(spread(deletions), 2) << " | " << false_tracks
       << " | " << fmt(spread(search), 1) << " |";
    if (sc.reacquire_after_s) md << " " << median_text(reacq) << " / " << max_text(reacq) << " | " << within << " |";
    md << "\n";
  }
  md << "\n";
}

}  // namespace

Status write_report(const EvaluationSpec& eval, const std::vector<RunOutcome>& runs, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "plots", ec);
  if (ec) return Unavailable("cannot create " + out_dir + ": " + ec.message());

  {  // One CSV row per run.
    std::ofstream csv(fs::path(out_dir) / "results.csv");
    if (!csv) return Unavailable("cannot write " + out_dir + "/results.csv");
    csv << "scenario,dataset,seed,status,samples,mse_2d,mse_3d,mse_2d_truth,mse_3d_truth,nees,nees_in_band,"
           "robot,nnd_percent,attempts,positives,wall_s,robot_rms_3d_truth,first_confirmed_s,confirmations,"
           "deletions,false_tracks,search_s,reacquired_s,lost\n";
    for (const auto& r : runs)
      for (const auto& rb : r.robots)
        csv << r.scenario << ',' << r.dataset << ',' << r.seed << ',' << (r.status.ok() ? "ok" : "failed") << ','
            << r.samples << ',' << r.mse_2d << ',' << r.mse_3d << ',' << r.mse_2d_truth << ',' << r.mse_3d_truth << ','
            << r.nees << ',' << r.nees_in_band << ',' << rb.robot << ',' << rb.nnd() << ',' << rb.attempts << ','
            << rb.positives << ',' << r.wall_seconds << ',' << rb.rms_3d_truth << ','
            << optional_text(rb.events.first_confirmed_s) << ',' << rb.events.confirmations << ','
            << rb.events.deletions << ',' << rb.events.false_tracks << ',' << rb.events.search_s << ','
            << optional_text(rb.events.reacquired_s) << ',' << (rb.lost() ? 1 : 0) << '\n';
  }

  std::ostringstream md;
  md << "# Results: " << eval.name << "\n\n"
     << runs.size() << " runs: " << eval.scenarios.size() << " scenarios x " << eval.datasets.size()
     << " datasets x " << eval.seeds << " seeds (from " << eval.first_seed << "), " << eval.duration_s
     << " s simulated each. Mean ± standard deviation over seeds. MSE in m², against the paper's reference "
        "(mean point / fitted square) and against the simulator's truth. NND in %. NEES: mean position NEES "
        "(3 = consistent) and the share of samples in the two-sided 95 % chi²(3) band.\n\n";
  for (const auto& sc : eval.scenarios) {
    md << "## " << sc.name << " (" << (sc.reference == Reference::kSquare ? "fitted square" : "mean point")
       << ")\n\n| dataset | MSE 2D | MSE 3D | paper 2D | paper 3D | NND | paper NND | MSE 2D truth | MSE 3D truth "
          "| NEES | in band | failed |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    LinePlot plot{"Error over time, " + sc.name + " (seed " + std::to_string(eval.first_seed) +
                      ", first evaluated robot), distance to the paper's reference",
                  "time (s)", "3D error (m)", {}};
    LinePlot plot_truth{"Error over time, " + sc.name + ", distance to the truth", "time (s)", "3D error (m)", {}};
    for (const auto& ds : eval.datasets) {
      std::vector<double> m2, m3, t2, t3, nees, band;
      std::map<std::string, std::vector<double>> nnd;
      int failed = 0;
      std::string first_error;
      for (const auto& r : runs) {
        if (r.scenario != sc.name || r.dataset != ds.name) continue;
        if (!r.status.ok()) {
          if (first_error.empty()) first_error = r.status.message();
          ++failed;
          continue;
        }
        m2.push_back(r.mse_2d), m3.push_back(r.mse_3d), t2.push_back(r.mse_2d_truth), t3.push_back(r.mse_3d_truth);
        nees.push_back(r.nees), band.push_back(100.0 * r.nees_in_band);
        for (const auto& rb : r.robots) nnd[rb.robot].push_back(rb.nnd());
        if (r.seed == eval.first_seed) {
          plot.series.push_back({ds.name, r.time, r.error_3d_reference});
          plot_truth.series.push_back({ds.name, r.time, r.error_3d_truth});
        }
      }
      std::string nnd_text, paper_nnd, paper2 = "-", paper3 = "-";
      for (const auto& [robot, v] : nnd) nnd_text += (nnd_text.empty() ? "" : ", ") + robot + " " + fmt(spread(v), 1);
      auto ps = eval.paper.find(sc.name);
      if (ps != eval.paper.end()) {
        auto pr = ps->second.find(ds.name);
        if (pr != ps->second.end()) {
          paper2 = fmt(pr->second.mse_2d), paper3 = fmt(pr->second.mse_3d);
          for (const auto& n : pr->second.nnd) paper_nnd += (paper_nnd.empty() ? "" : ", ") + (n ? fmt(*n, 1) : "-");
        }
      }
      md << "| " << ds.name << " | " << fmt(spread(m2)) << " | " << fmt(spread(m3)) << " | " << paper2 << " | "
         << paper3 << " | " << (nnd_text.empty() ? "-" : nnd_text) << " | " << (paper_nnd.empty() ? "-" : paper_nnd)
         << " | " << fmt(spread(t2)) << " | " << fmt(spread(t3)) << " | " << fmt(spread(nees), 2) << " | "
         << fmt(spread(band), 1) << " % | " << failed << " |\n";
      if (!first_error.empty()) md << "\n> " << ds.name << ": first failure: " << first_error << "\n\n";
    }
    md << "\n";
    track_life_table(md, eval, sc, runs);
    const std::string base = "plots/error_" + slug(sc.name);
    std::ofstream(fs::path(out_dir) / (base + ".svg")) << plot.to_svg();
    std::ofstream(fs::path(out_dir) / (base + "_truth.svg")) << plot_truth.to_svg();
    md << "\n![" << sc.name << "](" << base << ".svg)\n\n![" << sc.name << " truth](" << base << "_truth.svg)\n\n";
  }
  std::ofstream(fs::path(out_dir) / "results.md") << md.str();
  return OkStatus();
}

}  // namespace mcdt::eval
