#pragma once
/// \file
/// The paper's experiment matrix (Sec. IV): scenarios x datasets x seeds, run in
/// deterministic simulation, scored the paper's way and against ground truth.
///
/// An evaluation file names the fleets (one per scenario), the datasets (an overlay
/// each: Online, No SPBC, No AS-ROI, MAV 1 only, MAV 2 only) and the paper's figures:
///
/// \code{.yaml}
///   evaluation: paper
///   duration_s: 120
///   seeds: 10
///   scenarios:
///     - {name: moving, fleet: ../two_drones_moving.yaml, reference: square, square_side: 3.0}
///   datasets:
///     - {name: Online, evaluate: [mav1, mav2]}
///     - {name: No SPBC, overlay: ../ablations/no_spbc.yaml, evaluate: [mav1, mav2]}
///   paper:
///     moving: {Online: {mse_2d: 0.030, mse_3d: 0.100, nnd: [91.0, 97.5]}}
/// \endcode
///
/// Every dataset of one seed runs the same world (person path, biases and noise draws
/// come from per-node seeded streams), so comparisons between datasets are paired.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mcdt/eval/run_recorder.hpp"
#include "mcdt/status.hpp"

namespace mcdt::eval {

enum class Reference { kMeanPoint, kSquare };

struct ScenarioSpec {
  std::string name;
  std::string fleet;  ///< absolute path
  Reference reference = Reference::kMeanPoint;
  double square_side = 3.0;
};

struct DatasetSpec {
  std::string name;
  std::string overlay;                ///< absolute path, or empty
  std::vector<std::string> evaluate;  ///< robot names whose tracks are scored
  /// Offline dataset: fly the flight recorded by the seed's online dataset (the first
  /// dataset without this flag) instead of following this run's own controllers, as the
  /// paper re-ran its offline datasets on the online flight's data.
  bool replay_online_flight = false;
};

/// A row of the paper's tables.
struct PaperFigures {
  double mse_2d = 0, mse_3d = 0;
  std::vector<std::optional<double>> nnd;  ///< per robot, percent; nullopt = "-"
};

struct EvaluationSpec {
  std::string name;
  std::string file;
  double duration_s = 120;
  int seeds = 10;
  std::uint64_t first_seed = 1;
  std::string track_port = "tracker.track";            ///< per robot
  std::string detections_port = "detector.detections"; ///< per robot
  std::string truth_port = "world/sim.truth";
  std::string world_node = "world/sim";  ///< node with record_flight / replay_flight params
  std::vector<ScenarioSpec> scenarios;
  std::vector<DatasetSpec> datasets;
  std::map<std::string, std::map<std::string, PaperFigures>> paper;  ///< scenario -> dataset -> row
  /// Absolute paths of overlays applied to every run before the dataset's own (e.g. the
  /// controller: `mcdt eval ... --overlay pipelines/controllers/formation_mpc.yaml`).
  std::vector<std::string> overlays;
};

/// Loads and checks an evaluation file (paths made absolute, relative to it).
Result<EvaluationSpec> load_evaluation_file(const std::string& path);

struct RobotScore {
  std::string robot;
  std::uint64_t attempts = 0;   ///< detector runs (frames on which detection was attempted)
  std::uint64_t positives = 0;  ///< runs that gave at least one person box
  double nnd() const { return attempts ? 100.0 * double(positives) / double(attempts) : 0.0; }
};

/// One scenario x dataset x seed.
struct RunOutcome {
  std::string scenario, dataset;
  std::uint64_t seed = 0;
  Status status;
  std::size_t samples = 0;       ///< track estimates scored (all evaluated robots)
  double mse_2d = 0, mse_3d = 0;              ///< against the paper's fitted reference
  double mse_2d_truth = 0, mse_3d_truth = 0;  ///< against the simulator's truth
  double nees = 0;               ///< mean position NEES (3 is consistent)
  double nees_in_band = 0;       ///< share of samples inside the two-sided 95 % chi2(3) band
  std::vector<RobotScore> robots;
  /// Error over time of the first evaluated robot's track (for the plots).
  std::vector<double> time, error_3d_reference, error_3d_truth;
  /// The run from above (the first evaluated robot's estimate), for the maps.
  RunTrace trace;
  double wall_seconds = 0;
};

/// How one run flies: its own controllers (optionally recording the flight), or a
/// recorded flight.
struct FlightFiles {
  std::string record;  ///< write the flight here (empty: don't)
  std::string replay;  ///< fly this recorded flight (empty: fly the controllers)
  /// video_writer nodes of the fleet write numbered PNGs into this folder (empty: as the
  /// fleet file says), for the report's annotated frames.
  std::string frames;
};

/// Runs one dataset of one scenario for one seed. `plugin_dirs` are searched in
/// addition to the default plugin paths.
RunOutcome run_one(const EvaluationSpec& eval, const ScenarioSpec& scenario, const DatasetSpec& dataset,
                   std::uint64_t seed, const FlightFiles& flight = {},
                   const std::vector<std::string>& plugin_dirs = {});

/// Runs the whole matrix on `jobs` threads; `progress(done, total)` after each run.
/// Per scenario and seed, the online datasets run first and record their flight into
/// `flight_dir` (<scenario>_seed<N>.csv); the offline ones replay it. With `report_dir`,
/// a fleet's video_writer nodes write PNGs to <report_dir>/frames/<scenario>_<dataset>_seed<N>/.
std::vector<RunOutcome> run_all(const EvaluationSpec& eval, int jobs, const std::string& flight_dir,
                                const std::function<void(int, int)>& progress = {},
                                const std::vector<std::string>& plugin_dirs = {},
                                const std::string& report_dir = {});

/// Writes into `out_dir`: results.md (mean and spread over seeds beside the paper's
/// figures), results.csv (one row per run), error-over-time plots (plots/*.svg), per run
/// a top-down map and per scenario and seed the drones' angular separation (maps/*.svg,
/// map_plot.hpp), and index.html: all of it in one self-contained page with per-seed
/// drill-down, annotated frames (when the runs wrote any) and the configuration.
Status write_report(const EvaluationSpec& eval, const std::vector<RunOutcome>& runs, const std::string& out_dir);

}  // namespace mcdt::eval
