// formation_mpc in the full two-drone pipeline (detector model, EKF, AS-ROI, SPBC),
// swapped in for `formation` by pipelines/controllers/formation_mpc.yaml; and the
// evaluation's per-run overlays (`mcdt eval --overlay`).

#include <cmath>
#include <string>
#include <vector>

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

// Three drones, each hearing both teammates through a queue port: the decentralised spread
// places them apart around the walking person and the repulsion keeps them apart. (With
// drone.yaml's `latest` binding each drone hears only the newest teammate: measured over
// these seeds, the smallest final gap is then 1-21 deg instead of 68-76 deg.)
struct ThreeDroneRun {
  double min_distance = 1e9, final_gap_deg = 0;
  bool ok = false;
};

ThreeDroneRun run_three_drones(std::uint64_t seed, bool queue_teammates) {
  ThreeDroneRun out;
  std::string robots;
  for (int i = 1; i <= 3; ++i)
    robots += "  - {name: mav" + std::to_string(i) + ", id: " + std::to_string(i) + ", pipeline: " + kPipelines +
              "drone.yaml}\n";
  const std::string yaml =
      "fleet: three\nmode: deterministic\nseed: 1\nduration_s: 60\nworld:\n  nodes:\n"
      "    - name: sim\n      plugin: sim_world\n      tick_hz: 40\n"
      "      params: {scenario: random_walk, person_speed: 1.0, robot_ids: [1, 2, 3], start_spacing_deg: 30}\n"
      "      inputs:\n        commands: {from: \"*/controller.command\", policy: queue, size: 64, feedback: true}\n"
      "    - name: bus\n      plugin: measurement_link\n      inputs:\n"
      "        in: {from: \"*/b2w.measurements\", policy: queue, size: 64}\nrobots:\n" + robots;
  auto registry = std::make_shared<mcdt::PluginRegistry>();
  mcdt::Diagnostics diags;
  if (!registry->load_directory(MCDT_PLUGIN_DIR).ok()) return out;
  auto spec = mcdt::load_config_string(yaml, "three.yaml", *registry, diags);
  if (!spec || !mcdt::apply_overlay_file(*spec, kPipelines + "controllers/formation_mpc.yaml", *registry, diags).ok()) {
    ADD_FAILURE() << diags.str();
    return out;
  }
  mcdt::PipelineSpec changed = std::move(*spec).release();  // validated again by from_spec
  for (auto& n : changed.nodes)
    for (auto& in : n.inputs)
      if (in.port == "teammates" && queue_teammates) in.policy = mcdt::InputPolicy::kQueue, in.queue_size = 64;
  mcdt::EngineOptions options;
  options.load_default_plugins = false;
  options.seed = seed;
  options.duration = mcdt::from_seconds(60.0);
  auto engine = mcdt::Engine::from_spec(std::move(changed), registry, options);
  if (!engine) {
    ADD_FAILURE() << engine.status().to_string();
    return out;
  }
  double gap = 0;
  (void)(*engine)->subscribe("world/sim.truth", [&](const mcdt::Packet& p) {
    const auto* g = p.get<mcdt::GroundTruth>();
    std::vector<double> bearings;
    for (std::size_t i = 0; i < g->robots.size(); ++i) {
      const Eigen::Vector3d d = g->robots[i].true_pose.position - g->person_position;
      bearings.push_back(std::atan2(d.y(), d.x()));
      for (std::size_t j = 0; j < i; ++j)
        out.min_distance =
            std::min(out.min_distance, (g->robots[i].true_pose.position - g->robots[j].true_pose.position).norm());
    }
    gap = 2 * M_PI;
    for (std::size_t i = 0; i < bearings.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) gap = std::min(gap, std::abs(std::remainder(bearings[i] - bearings[j], 2 * M_PI)));
  });
  out.ok = (*engine)->run().status.ok();
  out.final_gap_deg = gap * 180 / M_PI;
  return out;
}

TEST(FormationMpcFleet, ThreeDronesSpreadAroundTheWalkingPerson) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const ThreeDroneRun r = run_three_drones(seed, true);
    ASSERT_TRUE(r.ok) << "seed " << seed;
    EXPECT_GE(r.min_distance, 2.0) << "seed " << seed;
    // Started 30 deg apart; the target is min(360/3, 90) = 90 deg. The bearings are the
    // truth's, the drones spread from their biased estimates: 60 deg is the floor.
    EXPECT_GE(r.final_gap_deg, 60.0) << "seed " << seed;
  }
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
