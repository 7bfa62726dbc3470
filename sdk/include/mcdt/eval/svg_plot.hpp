#pragma once
/// \file
/// A small line-plot writer (SVG), so results plots need nothing outside the SDK.
///
/// \code
///   mcdt::eval::LinePlot plot{"Error over time", "time (s)", "error (m)"};
///   plot.series.push_back({"online", t, err});
///   std::ofstream("err.svg") << plot.to_svg();
/// \endcode

#include <string>
#include <vector>

namespace mcdt::eval {

struct Series {
  std::string name;
  std::vector<double> x, y;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  int width = 900, height = 360;

  /// The plot as an SVG document; axes with ticks, one coloured polyline per series, a legend.
  std::string to_svg() const;
};

}  // namespace mcdt::eval
