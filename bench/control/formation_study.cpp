// The formation controllers in the issue-13 scenario: two drones following a person on
// a random walk at 1.6 m/s turning every 2 s on average, 120 s, the full pipeline of
// pipelines/drone.yaml (detector model, EKF, AS-ROI, SPBC) per drone.
//
//   build/bin/mcdt_formation_study [seeds=50] [threads=2] [first_seed=1]
//
// Per controller (formation; formation_mpc; formation_mpc without the spread) and seed:
//   separation: the bearing angle between the drones around the true person (deg), share
//               of the time >= 60 deg after the first 5 s, and its minimum;
//   in view:    share of frames with the person's true box inside each image;
//   lost:       over the last 10 s the person is inside neither camera's image in most
//               frames (the drones no longer see it and do not come back);
//   error:      mav1's horizontal track error over the last 10 s (most of it is the
//               drones' common self-pose bias, docs/results.md).

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <mcdt/config.hpp>
#include <mcdt/control/formation_geometry.hpp>
#include <mcdt/engine.hpp>
#include <mcdt/log.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/messages/track.hpp>

namespace {

const std::string kPipelines = std::string(MCDT_SOURCE_DIR) + "/pipelines/";
constexpr double kDuration = 120.0;

struct Variant {
  const char* name;
  const char* overlay;  // relative to pipelines/, or nullptr
  double spread_gain;   // < 0: the plugin's default
};

struct SeedResult {
  double separation_held = 0, min_separation = 360, in_view = 0, final_error = 0;  // error: m
  bool lost = false, ok = false;
};

SeedResult run_seed(const Variant& v, std::uint64_t seed, const std::shared_ptr<mcdt::PluginRegistry>& registry) {
  SeedResult out;
  mcdt::Diagnostics diags;
  auto spec = mcdt::load_config_file(kPipelines + "two_drones_moving.yaml", *registry, diags);
  if (!spec) return out;
  if (v.overlay && !mcdt::apply_overlay_file(*spec, kPipelines + v.overlay, *registry, diags).ok()) return out;
  mcdt::PipelineSpec study = std::move(*spec).release();  // changed below, validated again by from_spec
  for (auto& n : study.nodes) {
    if (n.name == "world/sim") {
      n.params.set("scenario", std::string("random_walk"));
      n.params.set("person_speed", 1.6);
      n.params.set("turn_interval", 2.0);
    }
    if (v.spread_gain >= 0 && n.name.size() > 11 && n.name.substr(n.name.size() - 11) == "/controller")
      n.params.set("spread_gain", v.spread_gain);
  }
  mcdt::EngineOptions options;
  options.load_default_plugins = false;
  options.seed = seed;
  options.duration = mcdt::from_seconds(kDuration);
  auto engine = mcdt::Engine::from_spec(std::move(study), registry, options);
  if (!engine) return out;
  long sep_samples = 0, sep_held = 0, frames = 0, in_view = 0, tail_samples = 0, tail_frames = 0, tail_in_view = 0;
  double tail_error = 0;
  mcdt::GroundTruth truth;
  (void)(*engine)->subscribe("world/sim.truth", [&](const mcdt::Packet& p) {
    truth = *p.get<mcdt::GroundTruth>();
    if (mcdt::seconds(p.stamp().capture_time) < 5.0 || truth.robots.size() < 2) return;
    const Eigen::Vector3d a = truth.robots[0].true_pose.position - truth.person_position;
    const Eigen::Vector3d b = truth.robots[1].true_pose.position - truth.person_position;
    const double sep =
        std::abs(mcdt::control::bearing_difference(std::atan2(a.y(), a.x()), std::atan2(b.y(), b.x()))) * 180 / M_PI;
    ++sep_samples;
    sep_held += sep >= 60.0;
    out.min_separation = std::min(out.min_separation, sep);
  });
  (void)(*engine)->subscribe("world/sim.view", [&](const mcdt::Packet& p) {
    const auto* view = p.get<mcdt::SimulatedView>();
    ++frames;
    const auto& b = view->person_box;
    const bool seen = view->person_in_front && b.left >= 0 && b.top >= 0 && b.right <= view->image_width &&
                      b.bottom <= view->image_height;
    in_view += seen;
    if (mcdt::seconds(p.stamp().capture_time) >= kDuration - 10.0) ++tail_frames, tail_in_view += seen;
  });
  (void)(*engine)->subscribe("mav1/tracker.track", [&](const mcdt::Packet& p) {
    if (mcdt::seconds(p.stamp().capture_time) < kDuration - 10.0) return;
    const auto* t = p.get<mcdt::Track>();
    ++tail_samples;
    tail_error += t->initialized ? (t->state.head<2>() - truth.person_position.head<2>()).norm() : 1e3;
  });
  const mcdt::RunSummary summary = (*engine)->run();
  out.ok = summary.status.ok();
  out.separation_held = sep_samples ? double(sep_held) / sep_samples : 0;
  out.in_view = frames ? double(in_view) / frames : 0;
  out.final_error = tail_samples ? tail_error / tail_samples : 1e3;
  out.lost = tail_frames == 0 || 2 * tail_in_view < tail_frames;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  mcdt::set_log_level(mcdt::LogLevel::kWarning);
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 50;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const int first_seed = argc > 3 ? std::atoi(argv[3]) : 1;
  if (seeds < 1 || threads < 1 || first_seed < 0) {
    std::fprintf(stderr, "usage: mcdt_formation_study [seeds >= 1] [threads >= 1] [first_seed >= 0]\n");
    return 1;
  }
  const Variant variants[] = {{"formation", nullptr, -1},
                              {"formation_mpc", "controllers/formation_mpc.yaml", -1},
                              {"formation_mpc, no spread", "controllers/formation_mpc.yaml", 0.0}};
  std::printf("| controller | lost seeds | separation >= 60 deg (mean share) | seeds with >= 95 %% | min separation (median over seeds) | person in view | track error, last 10 s (median of the kept seeds) | failed runs |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Variant& v : variants) {
    std::vector<SeedResult> results(seeds);
    std::atomic<int> next{0};
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        auto registry = std::make_shared<mcdt::PluginRegistry>();
        if (!registry->load_directory(MCDT_PLUGIN_DIR).ok()) return;
        for (int s; (s = next++) < seeds;) results[s] = run_seed(v, static_cast<std::uint64_t>(first_seed + s), registry);
      });
    for (auto& t : pool) t.join();
    int lost = 0, held95 = 0, failed = 0;
    double held = 0, view = 0;
    std::vector<double> errors;
    std::vector<double> mins;
    std::string lost_list;
    for (int s = 0; s < seeds; ++s) {
      const SeedResult& r = results[s];
      if (!r.ok) ++failed;
      if (r.lost) lost_list += (lost++ ? "," : "") + std::to_string(first_seed + s);
      held += r.separation_held / seeds;
      held95 += r.separation_held >= 0.95;
      view += r.in_view / seeds;
      mins.push_back(r.min_separation);
      if (!r.lost) errors.push_back(r.final_error);
    }
    if (std::getenv("MCDT_STUDY_VERBOSE"))
      for (int s = 0; s < seeds; ++s)
        std::fprintf(stderr, "%s seed %d: separation held %.2f min %.1f, in view %.3f, final error %.2f m\n", v.name,
                     first_seed + s, results[s].separation_held, results[s].min_separation, results[s].in_view,
                     results[s].final_error);
    std::sort(mins.begin(), mins.end());
    std::sort(errors.begin(), errors.end());
    std::printf("| %s | %d of %d%s%s%s | %.1f %% | %d of %d | %.1f deg | %.2f %% | %.2f m | %d |\n", v.name, lost,
                seeds, lost ? " (" : "", lost_list.c_str(), lost ? ")" : "", 100 * held, held95, seeds,
                mins[seeds / 2], 100 * view, errors.empty() ? NAN : errors[errors.size() / 2], failed);
    std::fflush(stdout);
  }
  return 0;
}
