// Top-down maps: the SVG has each element, the ellipses have the covariance's shape,
// and the angular separation is the geometry's.
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include <mcdt/eval/map_plot.hpp>

#include "text_helpers.hpp"
#include "trace_fixture.hpp"

using namespace mcdt::eval;

using mcdt::eval::fixture::count;

namespace {

double attr(const std::string& element, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(element, m, std::regex(" " + name + "=\"([-0-9.]+)\""))) return NAN;
  return std::stod(m[1]);
}

}  // namespace

TEST(TopDownMap, HasPathsEllipsesReferenceAndLegend) {
  const RunTrace t = fixture::square_walk_trace();
  MapOptions opt;  // one ellipse per 5 s of the 40 s estimate: 0, 5, ..., 40
  opt.ellipse_every_s = 5.0;
  opt.heading_every_s = 10.0;
  const std::string svg = top_down_map_svg(t, "moving / Online / seed 1", opt);
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline class=\"truth\""), 1u);
  EXPECT_EQ(count(svg, "<polyline class=\"estimate\""), 1u);
  EXPECT_EQ(count(svg, "<polyline class=\"robot\""), 2u);
  EXPECT_EQ(count(svg, "<ellipse class=\"covariance\""), 9u);
  EXPECT_EQ(count(svg, "<path class=\"heading\""), 2u * 5u);  // per drone at 0, 10, 20, 30, 40 s
  EXPECT_EQ(count(svg, "<rect class=\"reference\""), 1u);
  EXPECT_EQ(count(svg, "<g class=\"legend\">"), 1u);
  for (const char* label : {"person, truth", "fused estimate (mav1)", "3-sigma covariance", "fitted square (paper)",
                            "drone 1 path, heading", "drone 2 path, heading"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  // Thinned to max_points per path: 401 samples -> at most 300 + the last.
  const auto truth_start = svg.find("<polyline class=\"truth\"");
  const std::string truth = svg.substr(truth_start, svg.find("/>", truth_start) - truth_start);
  EXPECT_LE(count(truth, ","), 301u);
  EXPECT_LT(svg.size(), 60'000u) << "maps stay small";
}

TEST(TopDownMap, EllipsesHaveTheCovarianceShapeAtTheSquaresScale) {
  const RunTrace t = fixture::square_walk_trace();
  const std::string svg = top_down_map_svg(t, "shape");
  const auto e0 = svg.find("<ellipse class=\"covariance\"");
  const std::string ellipse = svg.substr(e0, svg.find("/>", e0) - e0);
  const auto r0 = svg.find("<rect class=\"reference\"");
  const std::string square = svg.substr(r0, svg.find("/>", r0) - r0);
  const double px_per_m = attr(square, "width") / 3.0;
  // sd 0.2 m east, 0.1 m north, 3 sigma: semi-axes 0.6 m and 0.3 m; the major axis east.
  EXPECT_NEAR(attr(ellipse, "rx"), 0.6 * px_per_m, 0.1);
  EXPECT_NEAR(attr(ellipse, "ry"), 0.3 * px_per_m, 0.1);
  const bool major_axis_east =
      ellipse.find("rotate(0.0 ") != std::string::npos || ellipse.find("rotate(-0.0 ") != std::string::npos;
  EXPECT_TRUE(major_axis_east) << ellipse;
}

TEST(TopDownMap, MeanPointReferenceIsACircle) {
  RunTrace t = fixture::square_walk_trace();
  t.reference_side = 0;
  const std::string svg = top_down_map_svg(t, "stationary");
  EXPECT_EQ(count(svg, "<circle class=\"reference\""), 1u);
  EXPECT_EQ(count(svg, "<rect class=\"reference\""), 0u);
  EXPECT_NE(svg.find("mean point (paper)"), std::string::npos);
}

TEST(AngularSeparation, IsTheAngleAtThePersonBetweenTheDrones) {
  RunTrace t = fixture::square_walk_trace();
  const auto series = angular_separation(t);
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].name, "drones 1-2");
  // At t = 0 the person is at the origin: drones east and north, 90 deg apart.
  ASSERT_FALSE(series[0].y.empty());
  EXPECT_NEAR(series[0].y.front(), 90.0, 1e-9);
  // Put drone 2 west of the origin: 180 deg; anywhere the angle stays in [0, 180].
  for (auto& p : t.robots[1].position) p = {-8, 0, 8};
  const auto opposite = angular_separation(t);
  EXPECT_NEAR(opposite[0].y.front(), 180.0, 1e-9);
  for (double v : opposite[0].y) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 180.0);
  }
  const std::string svg = angular_separation_plot(t, "separation").to_svg();
  EXPECT_NE(svg.find("angular separation (deg)"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
}
