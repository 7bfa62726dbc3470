#include "mcdt/eval/map_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "mcdt/estimation/ellipse.hpp"
#include "svg_util.hpp"

namespace mcdt::eval {

namespace {

constexpr const char* kTruth = "#222222";
constexpr const char* kEstimate = "#1f77b4";
constexpr const char* kReference = "#2ca02c";
constexpr int kSeparationPoints = 600;  // per pair: a 0.2 s step over 120 s
const char* robot_colour(std::size_t i) { return svg::colour(i + 3); }  // after blue, red, green

/// World metres -> SVG pixels, equal scale on both axes, north up.
struct MapFrame {
  double x0 = 0, y1 = 0, scale = 1, left = 0, top = 0;
  double X(double x) const { return left + (x - x0) * scale; }
  double Y(double y) const { return top + (y1 - y) * scale; }
};

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
};

Bounds bounds_of(const RunTrace& t) {
  Bounds b;
  for (const auto& p : t.truth) b.add(p.x(), p.y());
  for (const auto& p : t.estimate) b.add(p.x(), p.y());
  for (const auto& r : t.robots)
    for (const auto& p : r.position) b.add(p.x(), p.y());
  const double h = t.reference_side / 2;
  b.add(t.reference_center.x() - h, t.reference_center.y() - h);
  b.add(t.reference_center.x() + h, t.reference_center.y() + h);
  if (!std::isfinite(b.x0)) b = Bounds{-1, 1, -1, 1};
  const double pad = 0.05 * std::max({b.x1 - b.x0, b.y1 - b.y0, 1.0});
  return Bounds{b.x0 - pad, b.x1 + pad, b.y0 - pad, b.y1 + pad};
}

/// Every k-th index so that at most `max_points` remain (the last always kept).
std::vector<std::size_t> thinned(std::size_t n, int max_points) {
  std::vector<std::size_t> idx;
  const std::size_t step = std::max<std::size_t>(1, (n + std::size_t(max_points) - 1) / std::size_t(max_points));
  for (std::size_t i = 0; i < n; i += step) idx.push_back(i);
  if (n && idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

void polyline(std::ostream& o, const char* cls, const char* colour, double width, const MapFrame& f,
              const std::vector<Eigen::Vector3d>& pts, int max_points, const char* dash = nullptr) {
  if (pts.empty()) return;
  o << "<polyline class=\"" << cls << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width << '"';
  if (dash) o << " stroke-dasharray=\"" << dash << '"';
  o << " points=\"";
  for (std::size_t i : thinned(pts.size(), max_points))
    if (pts[i].allFinite()) o << f.X(pts[i].x()) << ',' << f.Y(pts[i].y()) << ' ';
  o << "\"/>\n";
}

void covariance_ellipses(std::ostream& o, const RunTrace& t, const MapFrame& f, const MapOptions& opt) {
  o << "<g fill=\"" << kEstimate << "\" fill-opacity=\"0.12\" stroke=\"" << kEstimate << "\" stroke-width=\"0.8\">\n";
  double next = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < t.estimate.size(); ++i) {
    if (t.estimate_time[i] < next) continue;
    auto e = estimation::covariance_ellipse(t.estimate[i].head<2>(), t.estimate_covariance[i].topLeftCorner<2, 2>(),
                                            opt.k_sigma);
    if (!e) continue;  // a non-PSD covariance is not drawn (the tracker's tests catch it)
    next = t.estimate_time[i] + opt.ellipse_every_s;
    const double cx = f.X(e->center.x()), cy = f.Y(e->center.y());
    // SVG's y points down: a counter-clockwise world angle is a negative SVG rotation.
    o << "<ellipse class=\"covariance\" cx=\"" << cx << "\" cy=\"" << cy << "\" rx=\""
      << std::max(0.5, e->semi_major * f.scale) << "\" ry=\"" << std::max(0.5, e->semi_minor * f.scale)
      << "\" transform=\"rotate(" << -e->angle_rad * 180.0 / M_PI << ' ' << cx << ' ' << cy << ")\"/>\n";
  }
  o << "</g>\n";
}

void heading_arrows(std::ostream& o, const RobotPath& r, const char* colour, const MapFrame& f, double every_s) {
  o << "<g stroke=\"" << colour << "\" stroke-width=\"1.5\" fill=\"none\">\n";
  double next = -std::numeric_limits<double>::infinity();
  const double len = 14;  // px
  for (std::size_t i = 0; i < r.position.size(); ++i) {
    if (r.time[i] < next || !r.position[i].allFinite() || !std::isfinite(r.yaw[i])) continue;
    next = r.time[i] + every_s;
    const double x = f.X(r.position[i].x()), y = f.Y(r.position[i].y());
    const double dx = std::cos(r.yaw[i]), dy = -std::sin(r.yaw[i]);  // SVG y down
    const double tx = x + len * dx, ty = y + len * dy;
    o << "<path class=\"heading\" d=\"M" << x << ',' << y << " L" << tx << ',' << ty << " M" << tx - 5 * dx + 4 * dy
      << ',' << ty - 5 * dy - 4 * dx << " L" << tx << ',' << ty << " L" << tx - 5 * dx - 4 * dy << ','
      << ty - 5 * dy + 4 * dx << "\"/>\n";
  }
  o << "</g>\n";
}

void reference(std::ostream& o, const RunTrace& t, const MapFrame& f) {
  const double cx = t.reference_center.x(), cy = t.reference_center.y();
  if (!std::isfinite(cx) || !std::isfinite(cy)) return;
  if (t.reference_side > 0) {
    const double h = t.reference_side / 2;
    o << "<rect class=\"reference\" x=\"" << f.X(cx - h) << "\" y=\"" << f.Y(cy + h) << "\" width=\""
      << t.reference_side * f.scale << "\" height=\"" << t.reference_side * f.scale << "\" fill=\"none\" stroke=\""
      << kReference << "\" stroke-width=\"2\" stroke-dasharray=\"6 3\"/>\n";
  } else {
    o << "<circle class=\"reference\" cx=\"" << f.X(cx) << "\" cy=\"" << f.Y(cy) << "\" r=\"5\" fill=\"none\" stroke=\""
      << kReference << "\" stroke-width=\"2\"/>\n";
  }
}

void axes(std::ostream& o, const Bounds& b, const MapFrame& f, double pw, double ph) {
  o << "<rect x=\"" << f.left << "\" y=\"" << f.top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#333\"/>\n";
  const double step = svg::nice_step(std::max(b.x1 - b.x0, b.y1 - b.y0), 6);
  for (double v = std::ceil(b.x0 / step) * step; v <= b.x1; v += step)
    o << "<line x1=\"" << f.X(v) << "\" y1=\"" << f.top << "\" x2=\"" << f.X(v) << "\" y2=\"" << f.top + ph
      << "\" stroke=\"#eee\"/><text x=\"" << f.X(v) << "\" y=\"" << f.top + ph + 15 << "\" text-anchor=\"middle\">"
      << v << "</text>\n";
  for (double v = std::ceil(b.y0 / step) * step; v <= b.y1; v += step)
    o << "<line x1=\"" << f.left << "\" y1=\"" << f.Y(v) << "\" x2=\"" << f.left + pw << "\" y2=\"" << f.Y(v)
      << "\" stroke=\"#eee\"/><text x=\"" << f.left - 5 << "\" y=\"" << f.Y(v) + 4 << "\" text-anchor=\"end\">" << v
      << "</text>\n";
  o << "<text x=\"" << f.left + pw / 2 << "\" y=\"" << f.top + ph + 32 << "\" text-anchor=\"middle\">east (m)</text>\n"
    << "<text transform=\"translate(14," << f.top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">north (m)</text>\n";
}

void legend(std::ostream& o, const RunTrace& t, double x, double y, const MapOptions& opt) {
  struct Entry {
    std::string label, colour;
    bool dashed, ellipse = false;
  };
  std::vector<Entry> entries{{"person, truth", kTruth, false},
                             {"fused estimate" + (t.estimate_robot.empty() ? "" : " (" + t.estimate_robot + ")"),
                              kEstimate, false}};
  char k[64];
  std::snprintf(k, sizeof k, "%g-sigma covariance", opt.k_sigma);
  entries.push_back({k, kEstimate, false, true});
  entries.push_back({t.reference_side > 0 ? "fitted square (paper)" : "mean point (paper)", kReference, true});
  for (std::size_t i = 0; i < t.robots.size(); ++i)
    entries.push_back({"drone " + std::to_string(t.robots[i].id) + " path, heading", robot_colour(i), false});
  o << "<g class=\"legend\">\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double ly = y + 18 * double(i);
    if (entries[i].ellipse)
      o << "<ellipse cx=\"" << x + 10 << "\" cy=\"" << ly << "\" rx=\"10\" ry=\"5\" fill=\"" << entries[i].colour
        << "\" fill-opacity=\"0.12\" stroke=\"" << entries[i].colour << "\" stroke-width=\"0.8\"/>";
    else
      o << "<line x1=\"" << x << "\" y1=\"" << ly << "\" x2=\"" << x + 20 << "\" y2=\"" << ly << "\" stroke=\""
        << entries[i].colour << "\" stroke-width=\"2\"" << (entries[i].dashed ? " stroke-dasharray=\"4 2\"" : "")
        << "/>";
    o << "<text x=\"" << x + 25 << "\" y=\"" << ly + 4 << "\">" << svg::escape(entries[i].label) << "</text>\n";
  }
  o << "</g>\n";
}

}  // namespace

std::string top_down_map_svg(const RunTrace& t, const std::string& title, const MapOptions& opt) {
  const double ml = 55, mr = 210, mt = 30, mb = 45;
  const Bounds b = bounds_of(t);
  const double avail_w = opt.width - ml - mr, avail_h = opt.height - mt - mb;
  MapFrame f;
  f.x0 = b.x0, f.y1 = b.y1, f.left = ml, f.top = mt;
  f.scale = std::min(avail_w / (b.x1 - b.x0), avail_h / (b.y1 - b.y0));
  const double pw = (b.x1 - b.x0) * f.scale, ph = (b.y1 - b.y0) * f.scale;

  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(1);
  // Equal axes leave room on one side: the picture shrinks to the plot.
  const int height = int(std::ceil(std::min<double>(opt.height, mt + ph + mb)));
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << opt.width << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << ml << "\" y=\"18\" font-size=\"14\">" << svg::escape(title) << "</text>\n";
  axes(o, b, f, pw, ph);
  // An early, uncertain estimate's ellipse can be far larger than the paths: clip to the plot.
  o << "<clipPath id=\"plot\"><rect x=\"" << ml << "\" y=\"" << mt << "\" width=\"" << pw << "\" height=\"" << ph
    << "\"/></clipPath>\n<g clip-path=\"url(#plot)\">\n";
  reference(o, t, f);
  for (std::size_t i = 0; i < t.robots.size(); ++i) {
    polyline(o, "robot", robot_colour(i), 1.2, f, t.robots[i].position, opt.max_points);
    heading_arrows(o, t.robots[i], robot_colour(i), f, opt.heading_every_s);
  }
  polyline(o, "truth", kTruth, 1.5, f, t.truth, opt.max_points);
  covariance_ellipses(o, t, f, opt);
  polyline(o, "estimate", kEstimate, 1.2, f, t.estimate, opt.max_points);
  o << "</g>\n";
  legend(o, t, ml + pw + 15, mt + 15, opt);
  o << "</svg>\n";
  return o.str();
}

std::vector<Series> angular_separation(const RunTrace& t) {
  std::vector<Series> out;
  for (std::size_t a = 0; a < t.robots.size(); ++a)
    for (std::size_t b = a + 1; b < t.robots.size(); ++b) {
      Series s{"drones " + std::to_string(t.robots[a].id) + "-" + std::to_string(t.robots[b].id), {}, {}};
      const RobotPath &ra = t.robots[a], &rb = t.robots[b];
      // Robot paths and the truth come from the same GroundTruth packets: same times.
      const std::size_t n = std::min({ra.time.size(), rb.time.size(), t.truth.size()});
      for (std::size_t i : thinned(n, kSeparationPoints)) {
        const Eigen::Vector2d da = (ra.position[i] - t.truth[i]).head<2>(), db = (rb.position[i] - t.truth[i]).head<2>();
        const double cross = da.x() * db.y() - da.y() * db.x();
        s.x.push_back(ra.time[i]);
        s.y.push_back(std::abs(std::atan2(cross, da.dot(db))) * 180.0 / M_PI);
      }
      out.push_back(std::move(s));
    }
  return out;
}

LinePlot angular_separation_plot(const RunTrace& trace, const std::string& title) {
  LinePlot p{title, "time (s)", "angular separation (deg)", angular_separation(trace)};
  p.height = 300;
  return p;
}

}  // namespace mcdt::eval
