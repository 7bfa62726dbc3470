// Wall time of a simulated fleet run: 120 s of the moving-person scenario with N drones,
// every drone running the full pipeline of pipelines/drone.yaml.
//
//   build/bin/mcdt_fleet_bench
//
// Counters: speedup = simulated / wall seconds; measurements = world measurements fused
// by all trackers; ns_per_measurement = wall time / that count (cost per drone x
// measurement: flat when the cost grows linearly).

#include <cstdio>
#include <string>

#include <benchmark/benchmark.h>

#include <mcdt/config.hpp>
#include <mcdt/engine.hpp>

namespace {

std::string fleet_yaml(int drones) {
  std::string ids, robots;
  for (int i = 1; i <= drones; ++i) {
    ids += (i > 1 ? ", " : "") + std::to_string(i);
    robots += "  - {name: mav" + std::to_string(i) + ", id: " + std::to_string(i) + ", pipeline: " +
              std::string(MCDT_SOURCE_DIR) + "/pipelines/drone.yaml}\n";
  }
  const double spacing = 360.0 / drones;
  return "fleet: bench\nmode: deterministic\nseed: 1\nduration_s: 120\nworld:\n  nodes:\n"
         "    - name: sim\n      plugin: sim_world\n      tick_hz: 40\n"
         "      params: {scenario: square, robot_ids: [" + ids + "], start_spacing_deg: " + std::to_string(spacing) +
         "}\n      inputs:\n        commands: {from: \"*/controller.command\", policy: queue, size: 256, feedback: true}\n"
         "    - name: bus\n      plugin: measurement_link\n      inputs:\n"
         "        in: {from: \"*/b2w.measurements\", policy: queue, size: 256}\nrobots:\n" + robots;
}

void BM_Fleet120s(benchmark::State& state) {
  const int drones = static_cast<int>(state.range(0));
  const std::string yaml = fleet_yaml(drones);
  double measurements = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto registry = std::make_shared<mcdt::PluginRegistry>();
    (void)registry->load_directory(MCDT_PLUGIN_DIR);
    mcdt::Diagnostics diags;
    auto spec = mcdt::load_config_string(yaml, "bench.yaml", *registry, diags);
    if (!spec) {
      state.SkipWithError(diags.str().c_str());
      return;
    }
    mcdt::EngineOptions options;
    options.load_default_plugins = false;
    auto engine = mcdt::Engine::from_spec(std::move(*spec), registry, options);
    if (!engine) {
      state.SkipWithError(engine.status().message().c_str());
      return;
    }
    state.ResumeTiming();
    mcdt::RunSummary s = (*engine)->run();
    state.PauseTiming();
    if (!s.status.ok()) {
      state.SkipWithError(s.status.message().c_str());
      return;
    }
    measurements = 0;
    for (const auto& n : s.nodes)
      if (n.type == "ekf_decel") measurements += static_cast<double>(n.runs);
    engine->reset();  // shutdown is not part of the run
    state.ResumeTiming();
  }
  state.counters["speedup"] = benchmark::Counter(120.0 * static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate);
  state.counters["measurements"] = measurements;
  state.counters["ns_per_measurement"] = benchmark::Counter(
      measurements * static_cast<double>(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Fleet120s)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
