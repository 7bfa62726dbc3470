#pragma once
/// \file
/// Top-down maps of one run (SVG, metres, north up, equal axes): the person's true path,
/// the fused estimate with its k-sigma ground-plane covariance ellipses at intervals,
/// each drone's true path with heading arrows, and the paper's reference (the fitted
/// square's outline, or the mean point); and the drones' angular separation around the
/// person over time (a LinePlot). Paths are thinned to `max_points` so files stay small.
///
/// SVG classes, for tools and tests: polyline.truth, polyline.estimate, polyline.robot,
/// ellipse.covariance, path.heading, rect.reference or circle.reference, g.legend.
///
/// \code
///   mcdt::eval::RunTrace trace = recorder.trace(0);
///   std::ofstream("map.svg") << mcdt::eval::top_down_map_svg(trace, "moving, seed 1");
///   std::ofstream("sep.svg") << mcdt::eval::angular_separation_plot(trace, "seed 1").to_svg();
/// \endcode

#include <string>
#include <vector>

#include "mcdt/eval/run_recorder.hpp"
#include "mcdt/eval/svg_plot.hpp"

namespace mcdt::eval {

struct MapOptions {
  double ellipse_every_s = 10.0;  ///< one covariance ellipse per this much estimate time
  double heading_every_s = 20.0;  ///< one heading arrow per drone per this much time
  double k_sigma = 3.0;           ///< ellipse size in standard deviations
  int max_points = 300;           ///< per path
  int width = 720, height = 560;  ///< at most; the height shrinks to a wide map
};

std::string top_down_map_svg(const RunTrace& trace, const std::string& title, const MapOptions& options = {});

/// Per pair of drones, the horizontal angle between their bearings from the person's
/// true position, in degrees [0, 180] (90 = the paper's ideal for two views).
std::vector<Series> angular_separation(const RunTrace& trace);
LinePlot angular_separation_plot(const RunTrace& trace, const std::string& title);

}  // namespace mcdt::eval
