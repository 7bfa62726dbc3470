// formation_mpc in the full two-drone pipeline (detector model, EKF, AS-ROI, SPBC),
// swapped in for `formation` by pipelines/controllers/formation_mpc.yaml; and the
// evaluation's per-run overlays (`mcdt eval --overlay`).

#include <cmath>

#include <gtest/gtest.h>

#include <mcdt/config.hpp>
#include <mcdt/engine.hpp>
#include <mcdt/eval/experiment.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/messages/track.hpp>

namespace {

const std::string kPipelines = std::string(MCDT_SOURCE_DIR) + "/pipelines/";

TEST(FormationMpcFleet, OneOverlayLineSwapsTheControllerAndTheFleetTracks) {
  auto registry = std::make_shared<mcdt::PluginRegistry>();
  ASSERT_TRUE(registry->load_directory(MCDT_PLUGIN_DIR).ok());
  mcdt::Diagnostics diags;
  auto spec = mcdt::load_config_file(kPipelines + "two_drones_moving.yaml", *registry, diags);
  ASSERT_TRUE(spec.ok()) << diags.str();
  ASSERT_TRUE(mcdt::apply_overlay_file(*spec, kPipelines + "controllers/formation_mpc.yaml", *registry, diags).ok())
      << diags.str();
  mcdt::EngineOptions options;
  options.load_default_plugins = false;
  options.seed = 3;
  options.duration = mcdt::from_seconds(30.0);
  auto engine = mcdt::Engine::from_spec(std::move(*spec), registry, options);
  ASSERT_TRUE(engine.ok()) << engine.status().to_string();
  double min_distance = 1e9;
  long frames = 0, in_view = 0;
  mcdt::Track last;
  ASSERT_TRUE((*engine)->subscribe("world/sim.truth", [&](const mcdt::Packet& p) {
    const auto& r = p.get<mcdt::GroundTruth>()->robots;
    min_distance = std::min(min_distance, (r[0].true_pose.position - r[1].true_pose.position).norm());
  }).ok());
  ASSERT_TRUE((*engine)->subscribe("world/sim.view", [&](const mcdt::Packet& p) {
    const auto* v = p.get<mcdt::SimulatedView>();
    ++frames;
    in_view += v->person_in_front && v->person_box.left >= 0 && v->person_box.right <= v->image_width &&
               v->person_box.top >= 0 && v->person_box.bottom <= v->image_height;
  }).ok());
  ASSERT_TRUE((*engine)->subscribe("mav1/tracker.track", [&](const mcdt::Packet& p) { last = *p.get<mcdt::Track>(); }).ok());
  const mcdt::RunSummary summary = (*engine)->run();
  ASSERT_TRUE(summary.status.ok()) << summary.status.to_string();
  const mcdt::NodeStats* ctl = summary.node("mav1/controller");
  ASSERT_NE(ctl, nullptr);
  EXPECT_EQ(ctl->type, "formation_mpc");
  EXPECT_GT(ctl->emitted, 150u);  // one command per track update, ~7.7 Hz
  EXPECT_EQ(ctl->errors, 0u);
  EXPECT_TRUE(last.initialized);
  EXPECT_GE(min_distance, 2.0);
  // The square at 1 m/s: the person stays in the images (the estimate, not the truth,
  // steers the drones; a regression guard, not a paper figure).
  EXPECT_GE(double(in_view) / frames, 0.95);
}

TEST(FormationMpcFleet, EvaluationOverlaysApplyToEveryRun) {
  auto eval = mcdt::eval::load_evaluation_file(kPipelines + "eval/paper.yaml");
  ASSERT_TRUE(eval.ok()) << eval.status().to_string();
  eval->duration_s = 15.0;
  const auto& moving = eval->scenarios[1];
  const auto& online = eval->datasets[0];
  const std::vector<std::string> dirs{MCDT_PLUGIN_DIR};
  const auto base = mcdt::eval::run_one(*eval, moving, online, 1, {}, dirs);
  eval->overlays = {kPipelines + "controllers/formation_mpc.yaml"};
  const auto mpc = mcdt::eval::run_one(*eval, moving, online, 1, {}, dirs);
  ASSERT_TRUE(base.status.ok()) << base.status.to_string();
  ASSERT_TRUE(mpc.status.ok()) << mpc.status.to_string();
  EXPECT_NE(base.mse_2d_truth, mpc.mse_2d_truth);  // another controller, another flight
  eval->overlays = {"/nonexistent/overlay.yaml"};
  const auto bad = mcdt::eval::run_one(*eval, moving, online, 1, {}, dirs);
  EXPECT_FALSE(bad.status.ok());
  EXPECT_NE(bad.status.message().find("/nonexistent/overlay.yaml"), std::string::npos) << bad.status.message();
}

}  // namespace
