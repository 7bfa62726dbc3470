// write_report: the files, and index.html self-contained with every table and image.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <mcdt/eval/experiment.hpp>

#include "text_helpers.hpp"
#include "trace_fixture.hpp"

namespace fs = std::filesystem;
using namespace mcdt::eval;

using mcdt::eval::fixture::count;
using mcdt::eval::fixture::slurp;

namespace {

EvaluationSpec two_seed_spec() {
  EvaluationSpec e;
  e.name = "unit";
  e.file = "/nonexistent/unit.yaml";
  e.seeds = 2;
  e.first_seed = 1;
  e.duration_s = 40;
  e.scenarios = {{"moving", "/nonexistent/fleet.yaml", Reference::kSquare, 3.0}};
  e.datasets = {{"Online", "", {"mav1"}, false}, {"No SPBC", "/nonexistent/no_spbc.yaml", {"mav1"}, true}};
  e.paper["moving"]["Online"] = {0.030, 0.100, {91.0}};
  return e;
}

RunOutcome run(const std::string& dataset, std::uint64_t seed) {
  RunOutcome r;
  r.scenario = "moving", r.dataset = dataset, r.seed = seed;
  r.samples = 401, r.mse_2d = 0.01 * double(seed), r.mse_3d = 0.02, r.nees = 3.1, r.nees_in_band = 0.93;
  r.robots = {{"mav1", 100, 90}};
  r.trace = fixture::square_walk_trace();
  for (std::size_t i = 0; i < r.trace.estimate_time.size(); ++i) {
    r.time.push_back(r.trace.estimate_time[i]);
    r.error_3d_reference.push_back(0.1);
    r.error_3d_truth.push_back(0.2);
  }
  return r;
}

std::string fresh_dir() {
  const fs::path d = fs::temp_directory_path() / ("mcdt_report_test_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d.string();
}

}  // namespace

TEST(EvaluationReport, WritesTablesPlotsMapsAndOneSelfContainedPage) {
  const std::string dir = fresh_dir();
  std::vector<RunOutcome> runs{run("Online", 1), run("No SPBC", 1), run("Online", 2), run("No SPBC", 2)};
  runs[3].status = mcdt::Unavailable("no initialized track estimate");
  runs[3].trace = {};
  // Annotated frames of one run, as a video_writer node writes them during `mcdt eval`.
  const fs::path frames = fs::path(dir) / "frames/moving_online_seed1/robot1";
  fs::create_directories(frames);
  for (int i = 1; i <= 5; ++i)
    cv::imwrite((frames / ("frame_00000" + std::to_string(i) + ".png")).string(),
                cv::Mat(24, 32, CV_8UC3, cv::Scalar(0, 40 * i, 0)));

  ASSERT_TRUE(write_report(two_seed_spec(), runs, dir).ok());
  for (const char* f : {"results.md", "results.csv", "index.html", "plots/error_moving.svg",
                        "plots/error_moving_truth.svg", "maps/moving_online_seed1.svg", "maps/moving_no_spbc_seed1.svg",
                        "maps/moving_online_seed2.svg", "maps/moving_seed1_separation.svg",
                        "maps/moving_seed2_separation.svg"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "maps/moving_no_spbc_seed2.svg")) << "a failed run has no map";

  const std::string html = slurp(fs::path(dir) / "index.html");
  // Tables: the scenario's, one per run in the drill-down, the two of the configuration.
  EXPECT_EQ(count(html, "<table>"), 1u + 4u + 2u);
  EXPECT_NE(html.find("<td>Online</td><td>0.015 ± 0.007</td>"), std::string::npos) << "mean ± sd of the two seeds";
  EXPECT_NE(html.find("failed: no initialized track estimate"), std::string::npos);
  // Images: 2 error plots; per seed a separation plot and a map per run that ran; 3 of the 5 frames.
  EXPECT_EQ(count(html, "<img "), 2u + (1u + 2u) + (1u + 1u) + 3u);
  EXPECT_EQ(count(html, "<img "), count(html, " src=\"data:image/"));
  EXPECT_EQ(count(html, "src=\"data:image/png;base64,"), 3u);
  EXPECT_EQ(html.find("http"), std::string::npos) << "nothing fetched from a network";
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(count(html, "<details>"), 2u);
  for (const char* cfg : {"/nonexistent/unit.yaml", "/nonexistent/fleet.yaml", "/nonexistent/no_spbc.yaml",
                          "MCDT SDK", "git commit", "seeds: 2 from 1"})
    EXPECT_NE(html.find(cfg), std::string::npos) << cfg;
  fs::remove_all(dir);
}
