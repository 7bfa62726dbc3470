// The two-drone fleet end to end, in deterministic mode, with the built plugins.

#include <cmath>
#include <cstring>
#include <functional>

#include <gtest/gtest.h>

#include <mcdt/config.hpp>
#include <mcdt/engine.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/messages/track.hpp>

namespace {

const std::string kPipelines = std::string(MCDT_SOURCE_DIR) + "/pipelines/";

struct Trace {
  std::vector<mcdt::Track> tracks;        // mav1's fused track
  std::vector<mcdt::TimeNs> track_stamps;
  mcdt::GroundTruth last_truth;
  mcdt::RunSummary summary;
};

/// Runs a fleet file for `duration` s; `edit` may change the spec before it runs.
Trace run_fleet(const std::string& file, double duration, std::uint64_t seed,
                const std::function<void(mcdt::PipelineSpec&)>& edit = {}, const std::string& overlay = {}) {
  Trace trace;
  auto registry = std::make_shared<mcdt::PluginRegistry>();
  EXPECT_TRUE(registry->load_directory(MCDT_PLUGIN_DIR).ok());
  mcdt::Diagnostics diags;
  auto spec = mcdt::load_config_file(kPipelines + file, *registry, diags);
  EXPECT_TRUE(spec.ok()) << diags.str();
  if (!spec) return trace;
  if (!overlay.empty()) EXPECT_TRUE(mcdt::apply_overlay_file(*spec, kPipelines + overlay, *registry, diags).ok()) << diags.str();
  mcdt::PipelineSpec changed = std::move(*spec).release();  // validated again by from_spec
  if (edit) edit(changed);
  mcdt::EngineOptions options;
  options.load_default_plugins = false;
  options.seed = seed;
  options.duration = mcdt::from_seconds(duration);
  auto engine = mcdt::Engine::from_spec(std::move(changed), registry, options);
  EXPECT_TRUE(engine.ok()) << engine.status().to_string();
  if (!engine) return trace;
  EXPECT_TRUE((*engine)->subscribe("mav1/tracker.track", [&](const mcdt::Packet& p) {
    trace.tracks.push_back(*p.get<mcdt::Track>());
    trace.track_stamps.push_back(p.stamp().capture_time);
  }).ok());
  EXPECT_TRUE((*engine)->subscribe("world/sim.truth", [&](const mcdt::Packet& p) {
    trace.last_truth = *p.get<mcdt::GroundTruth>();
  }).ok());
  trace.summary = (*engine)->run();
  return trace;
}

// Every runnable pipeline the SDK ships loads, validates and builds an engine with the
// built plugins (the per-robot drone*.yaml come in through the fleets).
TEST(Fleet, EveryShippedPipelineLoadsAndBuilds) {
  auto registry = std::make_shared<mcdt::PluginRegistry>();
  ASSERT_TRUE(registry->load_directory(MCDT_PLUGIN_DIR).ok());
  for (const char* file : {"demo.yaml", "two_drones_moving.yaml", "two_drones_stationary.yaml",
                           "two_drones_moving_hog.yaml", "two_drones_moving_hog_video.yaml",
                           "two_drones_moving_nanodet.yaml"}) {  // nodes open at run, not here: no model needed
    mcdt::Diagnostics diags;
    auto spec = mcdt::load_config_file(kPipelines + file, *registry, diags);
    ASSERT_TRUE(spec.ok()) << file << ": " << diags.str();
    mcdt::EngineOptions options;
    options.load_default_plugins = false;
    options.duration = mcdt::from_seconds(0.1);
    auto engine = mcdt::Engine::from_spec(std::move(*spec), registry, options);
    EXPECT_TRUE(engine.ok()) << file << ": " << engine.status().to_string();
  }
}

TEST(Fleet, TwoRunsOfTheSameSeedAreBitIdentical) {
  Trace a = run_fleet("two_drones_moving.yaml", 20.0, 5);
  Trace b = run_fleet("two_drones_moving.yaml", 20.0, 5);
  ASSERT_TRUE(a.summary.status.ok()) << a.summary.status.to_string();
  ASSERT_GT(a.tracks.size(), 50u);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    ASSERT_EQ(a.track_stamps[i], b.track_stamps[i]) << i;
    // Bit for bit: compare the bytes, not within a tolerance.
    ASSERT_EQ(0, std::memcmp(a.tracks[i].state.data(), b.tracks[i].state.data(), sizeof(double) * 6)) << i;
    ASSERT_EQ(0, std::memcmp(a.tracks[i].covariance.data(), b.tracks[i].covariance.data(), sizeof(double) * 36)) << i;
  }
  Trace c = run_fleet("two_drones_moving.yaml", 20.0, 6);
  ASSERT_FALSE(c.tracks.empty());
  EXPECT_NE(a.tracks.back().state, c.tracks.back().state);  // another seed, another world
}

TEST(Fleet, TracksThePersonAndCountsSkippedFrames) {
  Trace t = run_fleet("two_drones_moving.yaml", 30.0, 1);
  ASSERT_TRUE(t.summary.status.ok()) << t.summary.status.to_string();
  ASSERT_FALSE(t.tracks.empty());
  EXPECT_TRUE(t.tracks.back().initialized);
  // A regression guard, not the paper's accuracy: the fused track stays within a few
  // metres of the truth. Most of the error is the robots' common self-pose bias (not
  // observable from the person) and the monocular depth bias (docs/results.md).
  int initialized = 0;
  for (const auto& tr : t.tracks) initialized += tr.initialized;
  EXPECT_GT(initialized, 150);  // of about 230 track outputs in 30 s
  const double err = (t.tracks.back().state.head<2>() - t.last_truth.person_position.head<2>()).norm();
  EXPECT_LT(err, 4.0);
  const mcdt::NodeStats* det = t.summary.node("mav1/detector");
  ASSERT_NE(det, nullptr);
  // 40 Hz frames into a 257 ms detector: about 3.89 runs per second, the rest dropped.
  EXPECT_NEAR(double(det->runs) / 30.0, 1.0 / 0.257, 0.2);
  ASSERT_FALSE(det->inputs.empty());
  EXPECT_GT(det->inputs[0].dropped, 30u * 30u);
}

TEST(Fleet, KeepsTrackingWhenTheOtherDroneStopsSending) {
  // From t = 10 s, nothing from robot 2 reaches the bus (fault injection on the link).
  Trace t = run_fleet("two_drones_moving.yaml", 40.0, 2, [](mcdt::PipelineSpec& spec) {
    for (auto& n : spec.nodes)
      if (n.name == "world/bus") {
        n.params.set("drop_from_robot", std::int64_t{2});
        n.params.set("drop_after_s", 10.0);
      }
  });
  ASSERT_TRUE(t.summary.status.ok()) << t.summary.status.to_string();
  const mcdt::NodeStats* rx = t.summary.node("mav1/rx");
  const mcdt::NodeStats* bus = t.summary.node("world/bus");
  ASSERT_NE(rx, nullptr);
  ASSERT_NE(bus, nullptr);
  EXPECT_GT(bus->did_not_run, 100u);  // robot 2's packets withheld after 10 s
  // mav1 goes on with its own detections: its track stays initialized and keeps being
  // updated to the end. (How well one drone tracks alone is measured by the MAV-only
  // datasets of `mcdt eval`, docs/results.md: poorly, with the paper's noise model.)
  ASSERT_FALSE(t.tracks.empty());
  EXPECT_TRUE(t.tracks.back().initialized);
  EXPECT_GT(mcdt::seconds(t.tracks.back().last_update), 35.0);
  EXPECT_EQ(rx->emitted + rx->did_not_run, rx->runs + rx->did_not_run);  // rx forwarded all it got
  EXPECT_LT(rx->runs, 200u);  // about 3.9 Hz x 10 s from robot 2, then nothing
}

TEST(Fleet, EveryAblationOverlayLoadsAndRuns) {
  for (const char* overlay : {"ablations/no_spbc.yaml", "ablations/no_asroi.yaml", "ablations/mav1_only.yaml",
                              "ablations/mav2_only.yaml"}) {
    Trace t = run_fleet("two_drones_stationary.yaml", 5.0, 1, {}, overlay);
    EXPECT_TRUE(t.summary.status.ok()) << overlay << ": " << t.summary.status.to_string();
    EXPECT_FALSE(t.tracks.empty()) << overlay;
  }
}

}  // namespace
