// The `mcdt` command line tool, run as a process.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace {

struct CliRun {
  int code = -1;
  std::string out;  // stdout and stderr together
};

CliRun mcdt(const std::string& args) {
  // --no-default-plugins keeps the test independent of $MCDT_PLUGIN_PATH and other
  // plugins in the build tree; the demo plugins are named explicitly.
  const std::string cmd = std::string(MCDT_CLI_PATH) + " " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string demo() { return std::string("--no-default-plugins --plugin-path ") + MCDT_PLUGIN_DIR + " "; }
std::string data(const std::string& f) { return std::string(MCDT_TEST_DATA_DIR) + "/data/" + f; }
bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

TEST(Cli, ValidateGoodFile) {
  CliRun r = mcdt("validate " + demo() + data("ok.yaml"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "ok.yaml: OK: pipeline 'cli_ok', 3 nodes, 2 edges")) << r.out;
}

TEST(Cli, ValidateBadFilePrintsEveryError) {
  CliRun r = mcdt("validate " + demo() + data("bad.yaml"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "bad.yaml:7:13: error: node 'doubler' (plugin 'gian'): unknown node type 'gian'; "
                              "did you mean 'gain'?"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "bad.yaml:12:21: error: node 'printer' (plugin 'scalar_printer'): parameter 'quiet'"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "bad.yaml:14:11: error: node 'printer' (plugin 'scalar_printer'): input 'in': "
                              "unknown node 'doublr'"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "invalid: 3 errors")) << r.out;
}

TEST(Cli, ValidateMissingFile) {
  CliRun r = mcdt("validate " + demo() + "/nonexistent/x.yaml");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "/nonexistent/x.yaml")) << r.out;
}

TEST(Cli, RunGoodFile) {
  CliRun r = mcdt("run " + demo() + data("ok.yaml"));
  EXPECT_EQ(r.code, 0) << r.out;
  // The summary table: one row per node.
  EXPECT_TRUE(contains(r.out, "did-not-run")) << r.out;
  EXPECT_TRUE(contains(r.out, "ticker")) << r.out;
  EXPECT_TRUE(contains(r.out, "doubler")) << r.out;
  EXPECT_TRUE(contains(r.out, "printer: 5 values, sum 30")) << r.out;  // 2 * (1+2+3+4+5)
  EXPECT_TRUE(contains(r.out, "deterministic mode")) << r.out;
}

// The printer ticks at 0, 0.1, ..., 0.9 s; the first value reaches it at 0.35 s, so the
// ticks at 0-0.3 s have no input (4 did-not-run, 6 runs).
TEST(Cli, RunVerboseShowsDidNotRunReasons) {
  CliRun r = mcdt("-v run " + demo() + data("reasons.yaml"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "did-not-run reasons (most frequent first):")) << r.out;
  EXPECT_TRUE(contains(r.out, "  printer (4): no input x4")) << r.out;
  CliRun quiet = mcdt("run " + demo() + data("reasons.yaml"));
  EXPECT_EQ(quiet.code, 0) << quiet.out;
  EXPECT_FALSE(contains(quiet.out, "did-not-run reasons")) << quiet.out;  // only with -v
}

TEST(Cli, RunOverridesDurationAndSeed) {
  CliRun r = mcdt("run " + demo() + data("ok.yaml") + " --duration 0.25 --seed 9 --mode deterministic");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(contains(r.out, "printer: 5 values")) << r.out;  // stopped before the 5th tick
}

TEST(Cli, RunInvalidFileFailsBeforeRunning) {
  CliRun r = mcdt("run " + demo() + data("bad.yaml"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "unknown node type 'gian'")) << r.out;
  EXPECT_FALSE(contains(r.out, "did-not-run")) << r.out;  // no summary: nothing ran
}

TEST(Cli, RunFailingNodeExitsNonZeroWithTheError) {
  CliRun r = mcdt("run --no-default-plugins --plugin-path " + std::string(MCDT_TEST_PLUGIN_DIR) +
               "/mcdt_test_good.so " + data("fails.yaml"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "boom from test_thrower")) << r.out;
}

TEST(Cli, ValidateWithOverlay) {
  CliRun r = mcdt("validate " + demo() + data("ok.yaml") + " --overlay " + data("overlay.yaml"));
  EXPECT_EQ(r.code, 0) << r.out;
  CliRun bad = mcdt("validate " + demo() + data("ok.yaml") + " --overlay " + data("bad_overlay.yaml"));
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_TRUE(contains(bad.out, "bad_overlay.yaml:3:3: error: node 'doubler' (plugin 'gain'): override 'doubler.gian': node "
                                "'doubler' (gain) has "
                                "no parameter 'gian'; did you mean 'gain'?"))
      << bad.out;
}

TEST(Cli, RunWithOverlayChangesTheResult) {
  CliRun r = mcdt("run " + demo() + data("ok.yaml") + " --overlay " + data("overlay.yaml"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "printer: 5 values, sum 45")) << r.out;  // gain 3
}

TEST(Cli, BadModeIsAUsageError) {
  CliRun r = mcdt("run " + demo() + data("ok.yaml") + " --mode fast");
  EXPECT_NE(r.code, 0) << r.out;
}

TEST(Cli, PluginsListsLoadedAndRefused) {
  CliRun r = mcdt("plugins " + demo() + "--plugin-path " + MCDT_TEST_PLUGIN_DIR);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "demo  (SDK ")) << r.out;
  EXPECT_TRUE(contains(r.out, "node types: counter_source, gain, scalar_printer")) << r.out;
  EXPECT_TRUE(contains(r.out, "Refused (")) << r.out;
  EXPECT_TRUE(contains(r.out, "built for plugin ABI 999")) << r.out;
}

TEST(Cli, InspectKnownType) {
  CliRun r = mcdt("inspect " + demo() + "gain");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "kind:    filter")) << r.out;
  EXPECT_TRUE(contains(r.out, "Inputs:")) << r.out;
  EXPECT_TRUE(contains(r.out, "mcdt.Scalar/1")) << r.out;
  EXPECT_TRUE(contains(r.out, "multiplier (unitless)")) << r.out;
  EXPECT_TRUE(contains(r.out, "[-1e+09, 1e+09]")) << r.out;
  EXPECT_TRUE(contains(r.out, "libmcdt_demo.so") || contains(r.out, "mcdt_demo.so")) << r.out;
}

TEST(Cli, InspectUnknownTypeSuggests) {
  CliRun r = mcdt("inspect " + demo() + "gian");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "did you mean 'gain'?")) << r.out;
  // The list holds every loaded type, sorted (the plugin directory has all the SDK's).
  EXPECT_TRUE(contains(r.out, "known node types: ")) << r.out;
  EXPECT_TRUE(contains(r.out, "counter_source, ")) << r.out;
  EXPECT_TRUE(contains(r.out, ", gain, ")) << r.out;
}

TEST(Cli, NoSubcommandIsAUsageError) {
  CliRun r = mcdt("");
  EXPECT_NE(r.code, 0) << r.out;
}

}  // namespace
