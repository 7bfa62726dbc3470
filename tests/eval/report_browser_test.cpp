// End to end with the built `mcdt` and plugins: a short `mcdt eval` writes index.html;
// headless Chromium (Debian's `chromium`) renders it, every image must load and the
// tables be there (skipped, with a message, when Chromium is not installed). And
// `mcdt run --report` writes its maps.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "text_helpers.hpp"

namespace fs = std::filesystem;

using mcdt::eval::fixture::count;
using mcdt::eval::fixture::slurp;

namespace {

std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return {};
}

class ReportInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("mcdt_report_browser_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    // One scenario, two datasets (one replays the other's flight), one seed, 8 s.
    const std::string cmd = std::string(MCDT_CLI_PATH) + " eval " + MCDT_SOURCE_DIR +
                            "/pipelines/eval/paper.yaml --seeds 1 --duration 8 --jobs 1 --scenario moving "
                            "--dataset Online --dataset 'No SPBC' --out " + dir_ + " > " + dir_ + ".log 2>&1";
    eval_rc_ = std::system(cmd.c_str());
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    fs::remove(dir_ + ".log");
  }
  /// Runs chromium headless on index.html with `args`; its stdout.
  static std::string chromium(const std::string& exe, const std::string& args) {
    const std::string profile = dir_ + "/chromium-profile";
    fs::remove_all(profile);
    const std::string cmd = "timeout 120 " + exe +
                            " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                            " --disable-background-networking --disable-component-update --disable-sync"
                            " --user-data-dir=" + profile + " " + args + " file://" + dir_ + "/index.html 2>/dev/null";
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
      char buf[65536];
      for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
      pclose(p);
    }
    return out;
  }
  static std::string dir_;
  static int eval_rc_;
};

std::string ReportInBrowser::dir_;
int ReportInBrowser::eval_rc_ = -1;

}  // namespace

TEST_F(ReportInBrowser, ShortEvalWritesTheReport) {
  ASSERT_EQ(eval_rc_, 0) << slurp(dir_ + ".log");
  const std::string html = slurp(dir_ + "/index.html");
  ASSERT_FALSE(html.empty());
  EXPECT_NE(html.find("<h2>moving (fitted square)</h2>"), std::string::npos);
  // 2 error plots + the seed's separation plot + one map per dataset.
  EXPECT_EQ(count(html, "<img "), 2u + 1u + 2u);
  EXPECT_TRUE(fs::exists(dir_ + "/maps/moving_online_seed1.svg"));
  EXPECT_TRUE(fs::exists(dir_ + "/maps/moving_seed1_separation.svg"));
}

TEST_F(ReportInBrowser, EveryImageLoadsAndTheTablesAreThereInChromium) {
  ASSERT_EQ(eval_rc_, 0) << slurp(dir_ + ".log");
  const std::string exe = find_chromium();
  if (exe.empty())
    GTEST_SKIP() << "chromium is not installed (Debian: apt-get install chromium): index.html was not checked "
                    "in a browser";
  const std::string html = slurp(dir_ + "/index.html");
  // --virtual-time-budget lets the page's load handler run before the DOM is dumped.
  const std::string dom = chromium(exe, "--virtual-time-budget=10000 --dump-dom");
  ASSERT_FALSE(dom.empty()) << "chromium printed nothing";
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-images-loaded=\"([0-9]+)/([0-9]+)\"")))
      << "the page's image check did not run";
  EXPECT_EQ(m[1], m[2]) << "images that failed to load in chromium";
  EXPECT_EQ(std::stoul(m[2]), count(html, "<img ")) << "chromium saw every image of the file";
  EXPECT_EQ(count(dom, "<table>"), count(html, "<table>"));
  EXPECT_GE(count(dom, "<table>"), 3u);

  const std::string shot = dir_ + "/screenshot.png";
  chromium(exe, "--window-size=1200,1600 --screenshot=" + shot);
  cv::Mat png = cv::imread(shot);
  ASSERT_FALSE(png.empty()) << "no screenshot at " << shot;
  EXPECT_EQ(png.cols, 1200);
  EXPECT_EQ(png.rows, 1600);
  cv::Scalar mean, sd;
  cv::meanStdDev(png, mean, sd);
  EXPECT_GT(sd[0], 10.0) << "the screenshot is blank";
}

// `mcdt run FLEET --report DIR`: one map per robot's estimate and the separation plot.
TEST(RunReport, WritesMapsOfOneFleetRun) {
  const std::string dir = (fs::temp_directory_path() / ("mcdt_run_report_" + std::to_string(::getpid()))).string();
  fs::remove_all(dir);
  const std::string cmd = std::string(MCDT_CLI_PATH) + " run " + MCDT_SOURCE_DIR +
                          "/pipelines/two_drones_moving.yaml --duration 10 --report " + dir + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* robot : {"mav1", "mav2"}) {
    const std::string svg = slurp(dir + "/map_" + robot + ".svg");
    EXPECT_EQ(count(svg, "<polyline class=\"truth\""), 1u) << robot;
    EXPECT_EQ(count(svg, "<polyline class=\"estimate\""), 1u) << robot;
    EXPECT_EQ(count(svg, "<polyline class=\"robot\""), 2u) << robot;
    EXPECT_GE(count(svg, "<ellipse class=\"covariance\""), 1u) << robot;
    EXPECT_EQ(count(svg, "class=\"reference\""), 0u) << "a plain run has no paper reference";
    EXPECT_NE(svg.find(std::string("fused estimate (") + robot + ")"), std::string::npos);
  }
  EXPECT_NE(slurp(dir + "/separation.svg").find("drones 1-2"), std::string::npos);
  fs::remove_all(dir);
}

TEST(RunReport, RefusesAFileWithoutRobots) {
  const std::string cmd = std::string(MCDT_CLI_PATH) + " run " + MCDT_SOURCE_DIR +
                          "/pipelines/demo.yaml --duration 1 --report /tmp/never_written_mcdt_report 2>&1";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    EXPECT_EQ(WEXITSTATUS(pclose(p)), 1) << out;
  }
  EXPECT_NE(out.find("--report: the file has no robots"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists("/tmp/never_written_mcdt_report"));
}
