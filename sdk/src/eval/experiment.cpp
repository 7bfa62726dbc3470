#include "mcdt/eval/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "mcdt/config.hpp"
#include "mcdt/engine.hpp"
#include "mcdt/eval/metrics.hpp"
#include "mcdt/eval/run_recorder.hpp"
#include "report_sections.hpp"

namespace fs = std::filesystem;

namespace mcdt::eval {

namespace {

std::string where(const std::string& file, const YAML::Node& n) {
  return file + ":" + std::to_string(n.Mark().line + 1) + ":" + std::to_string(n.Mark().column + 1);
}

std::string absolute_from(const std::string& base_file, const std::string& rel) {
  fs::path p(rel);
  if (p.is_relative()) p = fs::path(base_file).parent_path() / p;
  return fs::weakly_canonical(p).string();
}

// chi-square(3) two-sided 95 % band for one sample.
constexpr double kChi3Low = 0.2158, kChi3High = 9.3484;

}  // namespace

bool RobotScore::lost() const {
  return nnd() < 20.0 || !(rms_3d_truth <= 5.0) || !events.first_confirmed_s;
}

Result<EvaluationSpec> load_evaluation_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return InvalidArgument(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                           ": " + e.msg);
  }
  EvaluationSpec spec;
  spec.file = fs::weakly_canonical(path).string();
  try {
    if (!root["evaluation"]) return InvalidArgument(path + ": missing 'evaluation: <name>' at the top");
    spec.name = root["evaluation"].as<std::string>();
    if (root["duration_s"]) spec.duration_s = root["duration_s"].as<double>();
    if (root["seeds"]) spec.seeds = root["seeds"].as<int>();
    if (root["first_seed"]) spec.first_seed = root["first_seed"].as<std::uint64_t>();
    if (root["track_port"]) spec.track_port = root["track_port"].as<std::string>();
    if (root["detections_port"]) spec.detections_port = root["detections_port"].as<std::string>();
    if (root["truth_port"]) spec.truth_port = root["truth_port"].as<std::string>();
    if (root["world_node"]) spec.world_node = root["world_node"].as<std::string>();
    if (!(spec.duration_s > 0 && std::isfinite(spec.duration_s)))
      return InvalidArgument(where(path, root["duration_s"]) + ": duration_s must be a positive number of seconds");
    if (spec.seeds < 1) return InvalidArgument(where(path, root["seeds"]) + ": seeds must be >= 1");
    for (const auto& s : root["scenarios"]) {
      ScenarioSpec sc;
      sc.name = s["name"].as<std::string>();
      if (!s["fleet"]) return InvalidArgument(where(path, s) + ": scenario '" + sc.name + "' needs 'fleet'");
      sc.fleet = absolute_from(path, s["fleet"].as<std::string>());
      const std::string ref = s["reference"] ? s["reference"].as<std::string>() : "mean_point";
      if (ref == "mean_point") sc.reference = Reference::kMeanPoint;
      else if (ref == "square") sc.reference = Reference::kSquare;
      else return InvalidArgument(where(path, s["reference"]) + ": reference must be mean_point or square, got '" + ref + "'");
      if (s["square_side"]) sc.square_side = s["square_side"].as<double>();
      for (const auto& r : s["evaluate"]) sc.evaluate.push_back(r.as<std::string>());
      if (s["reacquire_after_s"]) {
        sc.reacquire_after_s = s["reacquire_after_s"].as<double>();
        if (!(*sc.reacquire_after_s >= 0) || !std::isfinite(*sc.reacquire_after_s))
          return InvalidArgument(where(path, s["reacquire_after_s"]) + ": reacquire_after_s must be a time >= 0, s");
      }
      spec.scenarios.push_back(sc);
    }
    for (const auto& d : root["datasets"]) {
      DatasetSpec ds;
      ds.name = d["name"].as<std::string>();
      if (d["overlay"]) ds.overlay = absolute_from(path, d["overlay"].as<std::string>());
      for (const auto& r : d["evaluate"]) ds.evaluate.push_back(r.as<std::string>());
      if (d["replay_online_flight"]) ds.replay_online_flight = d["replay_online_flight"].as<bool>();
      if (ds.evaluate.empty())
        return InvalidArgument(where(path, d) + ": dataset '" + ds.name + "' needs 'evaluate: [robot, ...]'");
      spec.datasets.push_back(ds);
    }
    for (const auto& sc : root["paper"]) {
      for (const auto& row : sc.second) {
        PaperFigures f;
        f.mse_2d = row.second["mse_2d"].as<double>();
        f.mse_3d = row.second["mse_3d"].as<double>();
        for (const auto& n : row.second["nnd"]) {
          if (n.IsNull() || n.as<std::string>() == "-") f.nnd.push_back(std::nullopt);
          else f.nnd.push_back(n.as<double>());
        }
        spec.paper[sc.first.as<std::string>()][row.first.as<std::string>()] = f;
      }
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                           ": " + e.msg);
  }
  if (spec.scenarios.empty() || spec.datasets.empty())
    return InvalidArgument(path + ": needs at least one scenario and one dataset");
  if (std::none_of(spec.datasets.begin(), spec.datasets.end(), [](const DatasetSpec& d) { return !d.replay_online_flight; }) )
    return InvalidArgument(path + ": every dataset replays the online flight, but none flies it: "
                                  "leave replay_online_flight off on one");
  return spec;
}

RunOutcome run_one(const EvaluationSpec& eval, const ScenarioSpec& scenario, const DatasetSpec& dataset_in,
                   std::uint64_t seed, const FlightFiles& flight, const std::vector<std::string>& plugin_dirs) {
  DatasetSpec dataset = dataset_in;
  if (!scenario.evaluate.empty()) dataset.evaluate = scenario.evaluate;
  RunOutcome out;
  out.scenario = scenario.name;
  out.dataset = dataset.name;
  out.seed = seed;
  const auto wall0 = std::chrono::steady_clock::now();

  auto registry = std::make_shared<PluginRegistry>();
  if (auto st = registry->load_default_paths(); !st.ok()) {
    out.status = st;
    return out;
  }
  for (const auto& d : plugin_dirs) (void)registry->load_directory(d);
  Diagnostics diags;
  auto spec = load_config_file(scenario.fleet, *registry, diags);
  if (!spec) {
    out.status = InvalidArgument(diags.str());
    return out;
  }
  std::vector<std::string> overlays = eval.overlays;
  if (!dataset.overlay.empty()) overlays.push_back(dataset.overlay);
  for (const auto& overlay : overlays) {
    if (auto st = apply_overlay_file(*spec, overlay, *registry, diags); !st.ok()) {
      out.status = InvalidArgument(diags.str().empty() ? st.message() : diags.str());
      return out;
    }
  }
  PipelineSpec run_spec = std::move(*spec).release();  // validated again by from_spec
  if (!flight.record.empty() || !flight.replay.empty()) {
    auto world = std::find_if(run_spec.nodes.begin(), run_spec.nodes.end(),
                              [&](const NodeSpec& n) { return n.name == eval.world_node; });
    if (world == run_spec.nodes.end()) {
      out.status = NotFound(scenario.fleet + ": no node '" + eval.world_node + "' to record or replay the flight");
      return out;
    }
    world->params.set("record_flight", flight.record);
    world->params.set("replay_flight", flight.replay);
  }
  if (!flight.frames.empty())
    for (auto& n : run_spec.nodes)
      if (n.type == "video_writer") {
        n.params.set("path", flight.frames);
        n.params.set("format", std::string("png"));
      }
  EngineOptions options;
  options.seed = seed;
  options.duration = from_seconds(eval.duration_s);
  options.mode = SchedulerMode::kDeterministic;
  auto engine = Engine::from_spec(std::move(run_spec), registry, options);
  if (!engine) {
    out.status = engine.status();
    return out;
  }
  Engine& e = **engine;

  TrackEventOptions event_options;
  event_options.reacquire_after_s = scenario.reacquire_after_s;
  RunRecorder recorder;
  const RecorderPorts ports{eval.truth_port, eval.track_port, eval.detections_port};
  if (Status st = recorder.attach(e, dataset.evaluate, ports, event_options); !st.ok()) {
    out.status = st;
    return out;
  }
  RunSummary summary = e.run();
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!summary.status.ok()) {
    out.status = summary.status;
    return out;
  }
  std::vector<Eigen::Vector3d> estimates, truth;
  std::vector<Eigen::Matrix3d> covariances;
  for (const auto& est : recorder.estimates()) {
    estimates.push_back(est.position);
    covariances.push_back(est.covariance);
    auto g = recorder.truth_at(from_seconds(est.time));
    truth.push_back(g ? *g : Eigen::Vector3d::Constant(std::nan("")));
  }
  out.robots.resize(dataset.evaluate.size());
  for (std::size_t i = 0; i < dataset.evaluate.size(); ++i) {
    out.robots[i] = {dataset.evaluate[i], recorder.attempts(int(i)), recorder.positives(int(i))};
    out.robots[i].events = recorder.events(int(i));
  }
  out.trace = recorder.trace(0);
  out.samples = estimates.size();
  if (estimates.empty()) {
    out.status = Unavailable("no initialized track estimate was produced by " + dataset.evaluate.front());
    return out;
  }
  ReferenceErrors ref;
  if (scenario.reference == Reference::kSquare) {
    SquareFit fit = fit_square(estimates, scenario.square_side);
    ref = fit.errors;
    out.trace.reference_center = fit.square.center;
    out.trace.reference_z = fit.square.z;
    out.trace.reference_side = fit.square.side;
  } else {
    ref = mean_point_errors(estimates);
    const Eigen::Vector3d m = mean_point(estimates);
    out.trace.reference_center = m.head<2>();
    out.trace.reference_z = m.z();
  }
  ReferenceErrors tru = truth_errors(estimates, truth);
  out.mse_2d = mean_square(ref.errors_2d);
  out.mse_3d = mean_square(ref.errors_3d);
  out.mse_2d_truth = mean_square(tru.errors_2d);
  out.mse_3d_truth = mean_square(tru.errors_3d);
  const auto nees = position_nees(estimates, covariances, truth);
  out.nees = mean(nees);
  out.nees_in_band = nees.empty() ? 0.0
                                  : double(std::count_if(nees.begin(), nees.end(), [](double v) {
                                      return v >= kChi3Low && v <= kChi3High;
                                    })) / double(nees.size());
  std::vector<double> sum_sq(out.robots.size(), 0.0);
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    const auto r = std::size_t(recorder.estimates()[k].robot);
    sum_sq[r] += tru.errors_3d[k] * tru.errors_3d[k];
    ++out.robots[r].samples;
  }
  for (std::size_t i = 0; i < out.robots.size(); ++i) {
    RobotScore& rb = out.robots[i];
    rb.rms_3d_truth = rb.samples ? std::sqrt(sum_sq[i] / double(rb.samples)) : std::nan("");
  }
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    const auto& est = recorder.estimates()[k];
    if (est.robot != 0) continue;
    out.time.push_back(est.time);
    out.error_3d_reference.push_back(ref.errors_3d[k]);
    out.error_3d_truth.push_back(tru.errors_3d[k]);
  }
  return out;
}

std::vector<RunOutcome> run_all(const EvaluationSpec& eval, int jobs, const std::string& flight_dir,
                                const std::function<void(int, int)>& progress,
                                const std::vector<std::string>& plugin_dirs, const std::string& report_dir) {
  // One job per scenario and seed: its online datasets, then its offline ones.
  struct Job {
    const ScenarioSpec* scenario;
    std::uint64_t seed;
  };
  std::vector<Job> jobs_todo;
  for (const auto& sc : eval.scenarios)
    for (int s = 0; s < eval.seeds; ++s) jobs_todo.push_back({&sc, eval.first_seed + std::uint64_t(s)});
  std::vector<const DatasetSpec*> order;
  for (const auto& ds : eval.datasets)
    if (!ds.replay_online_flight) order.push_back(&ds);
  for (const auto& ds : eval.datasets)
    if (ds.replay_online_flight) order.push_back(&ds);
  std::error_code ec;
  fs::create_directories(flight_dir, ec);

  const int total = static_cast<int>(jobs_todo.size() * order.size());
  std::vector<RunOutcome> results(static_cast<std::size_t>(total));
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (std::size_t j; (j = next.fetch_add(1)) < jobs_todo.size();) {
      const Job& job = jobs_todo[j];
      const std::string file =
          (fs::path(flight_dir) / (job.scenario->name + "_seed" + std::to_string(job.seed) + ".csv")).string();
      bool recorded = false;
      for (std::size_t k = 0; k < order.size(); ++k) {
        FlightFiles flight;
        if (!order[k]->replay_online_flight && !recorded) flight.record = file, recorded = true;
        if (order[k]->replay_online_flight) flight.replay = file;
        if (!report_dir.empty())
          flight.frames = (fs::path(report_dir) / report::frames_folder(job.scenario->name, order[k]->name, job.seed))
                              .string();
        RunOutcome& r = results[j * order.size() + k];
        r = run_one(eval, *job.scenario, *order[k], job.seed, flight, plugin_dirs);
        const int d = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress(d, total);
        }
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::max(1, std::min<int>(jobs, static_cast<int>(jobs_todo.size()))); ++t)
    threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  return results;
}

}  // namespace mcdt::eval
