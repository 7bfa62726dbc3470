#include "mcdt/geometry/search_windows.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "geometry/detail/quick_checks.hpp"
#include "mcdt/geometry/pinhole.hpp"

namespace mcdt::geometry {

namespace {

constexpr std::size_t kMaxWindows = 1000;  // a guard against degenerate geometry only
constexpr double kOverlapMargin = 1.15;    // bands and windows overlap by this x the person

double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).head<2>().norm();
}

/// A person of height h with its feet at `feet`, in pixels; nullopt when not in front.
std::optional<double> person_pixels(const CameraIntrinsics& K, const Pose& pose, const CameraMount& mount,
                                    const Eigen::Vector3d& feet, double h) {
  auto f = project_world_point(K, pose, mount, feet);
  auto t = project_world_point(K, pose, mount, feet + Eigen::Vector3d(0, 0, h));
  if (!f || !t) return std::nullopt;
  return f->pixel.y() - t->pixel.y();
}

/// One band: the window height for a band whose bottom row is `bottom`, its feet row's
/// ground point and the person's size there. nullopt when no ground is in view.
struct Band {
  double height = 0, person_px = 0;
  Eigen::Vector3d ground;
};

std::optional<Band> size_band(const CameraIntrinsics& K, const Pose& pose, const CameraMount& mount,
                              double column, double bottom, const SearchWindowOptions& o) {
  auto g = ground_point(K, pose, mount, {column, bottom}, o.ground_z);
  if (!g) return std::nullopt;
  auto p = person_pixels(K, pose, mount, *g, o.height.mean);
  if (!p || !(*p > 0)) return std::nullopt;
  Band band{*p / o.fill, *p, *g};
  // H = p(range at the middle feet row) / fill: p shrinks as H grows, so this settles.
  for (int i = 0; i < 12; ++i) {
    const double feet_mid = bottom - 0.5 * (band.height - band.person_px);
    auto gm = ground_point(K, pose, mount, {column, feet_mid}, o.ground_z);
    if (!gm) break;
    auto pm = person_pixels(K, pose, mount, *gm, o.height.mean);
    if (!pm || !(*pm > 0)) break;
    const double next = *pm / o.fill;
    const bool settled = std::abs(next - band.height) < 0.5;
    band = Band{next, *pm, *gm};
    if (settled) break;
  }
  return band;
}

/// 0..n-1 from the middle outward (the camera faces where the robot expects the person).
std::vector<int> centre_out(int n) {
  std::vector<int> idx(std::size_t(std::max(n, 0)));
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(),
                   [n](int a, int b) { return std::abs(2 * a - (n - 1)) < std::abs(2 * b - (n - 1)); });
  return idx;
}

Status check_options(const SearchWindowOptions& o) {
  if (!(o.fill > 0 && o.fill < 1) || !(o.aspect > 0) || !std::isfinite(o.aspect) || !(o.max_range > 0) ||
      !std::isfinite(o.max_range) || !std::isfinite(o.ground_z) || !(o.height.mean > 0) ||
      !std::isfinite(o.height.mean)) {
    return InvalidArgument("search_windows: need 0 < fill < 1, aspect > 0, max_range > 0, a finite ground_z and a "
                           "positive person height");
  }
  return OkStatus();
}

}  // namespace

std::optional<Eigen::Vector3d> ground_point(const CameraIntrinsics& K, const Pose& pose, const CameraMount& mount,
                                            const Eigen::Vector2d& uv, double ground_z) {
  auto ray = pixel_to_world_ray(K, pose, mount, uv);
  if (!ray || !(ray->z() < -1e-9)) return std::nullopt;
  const Eigen::Vector3d c = camera_in_world(pose, mount).t;
  const double s = (ground_z - c.z()) / ray->z();
  if (!(s > 0)) return std::nullopt;
  return c + s * *ray;
}

std::vector<Eigen::Vector3d> ground_footprint(const CameraIntrinsics& K, const Pose& pose, const CameraMount& mount,
                                              double max_range, double ground_z, int samples_per_edge) {
  const double W = K.width, H = K.height;
  const int n = std::max(1, samples_per_edge);
  std::vector<Eigen::Vector2d> border;
  for (int i = 0; i < n; ++i) border.emplace_back(W * i / n, 0);
  for (int i = 0; i < n; ++i) border.emplace_back(W, H * i / n);
  for (int i = 0; i < n; ++i) border.emplace_back(W - W * i / n, H);
  for (int i = 0; i < n; ++i) border.emplace_back(0, H - H * i / n);
  const Eigen::Vector3d c = camera_in_world(pose, mount).t;
  std::vector<Eigen::Vector3d> out;
  for (const auto& uv : border) {
    auto g = ground_point(K, pose, mount, uv, ground_z);
    if (g && horizontal_distance(*g, c) <= max_range) {
      out.push_back(*g);
      continue;
    }
    auto ray = pixel_to_world_ray(K, pose, mount, uv);
    if (!ray || ray->head<2>().norm() < 1e-9) continue;
    const Eigen::Vector2d d = ray->head<2>().normalized();
    out.emplace_back(c.x() + max_range * d.x(), c.y() + max_range * d.y(), ground_z);
  }
  return out;
}

Result<std::vector<SearchWindow>> search_windows(const CameraIntrinsics& K, const Pose& pose,
                                                 const CameraMount& mount, const SearchWindowOptions& o) {
  MCDT_RETURN_IF_ERROR(detail::quick_check_intrinsics(K).with_context("search_windows"));
  MCDT_RETURN_IF_ERROR(check_options(o));
  if (!pose.position.allFinite() || !pose.rpy.allFinite())
    return InvalidArgument("search_windows: the pose has a NaN/inf entry");
  const double W = K.width, H = K.height, column = 0.5 * W;
  const Eigen::Vector3d cam = camera_in_world(pose, mount).t;
  std::vector<SearchWindow> out;
  for (double bottom = H; bottom > 0 && out.size() < kMaxWindows;) {
    auto bottom_ground = ground_point(K, pose, mount, {column, bottom}, o.ground_z);
    if (!bottom_ground || horizontal_distance(*bottom_ground, cam) > o.max_range) break;
    auto band = size_band(K, pose, mount, column, bottom, o);
    if (!band) break;
    const double height = std::min(band->height, bottom);
    const double top = bottom - height;
    const double width = std::min(o.aspect * height, W);
    const double overlap = std::min(0.5 * kOverlapMargin * band->person_px, 0.5 * width);
    const int n = width >= W ? 1 : int(std::ceil((W - overlap) / (width - overlap) - 1e-9));
    const double feet_row = bottom - 0.5 * (height - band->person_px);
    for (int i : centre_out(n)) {
      const double x = n == 1 ? 0.5 * (W - width) : (W - width) * i / (n - 1);
      SearchWindow w;
      w.rect = {x, top, width, height};
      auto g = ground_point(K, pose, mount, {x + 0.5 * width, feet_row}, o.ground_z);
      w.ground = g ? *g : band->ground;
      w.range = horizontal_distance(w.ground, cam);
      w.person_px = person_pixels(K, pose, mount, w.ground, o.height.mean).value_or(band->person_px);
      w.centre_offset_px = std::hypot(x + 0.5 * width - 0.5 * W, top + 0.5 * height - 0.5 * H);
      out.push_back(w);
    }
    if (top <= 0) break;
    // The next band's feet rows start where this band's end: one person height overlap,
    // widened by kOverlapMargin for the person's size varying across the band.
    const double next = top + kOverlapMargin * band->person_px;
    if (!(next < bottom - 0.5)) break;
    bottom = next;
  }
  return out;
}

std::vector<std::size_t> search_order(const std::vector<SearchWindow>& windows,
                                      const std::optional<Eigen::Vector3d>& seed, SearchStart start) {
  std::vector<std::size_t> order(windows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (seed && seed->allFinite()) {
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return horizontal_distance(windows[a].ground, *seed) < horizontal_distance(windows[b].ground, *seed);
    });
  } else if (start == SearchStart::kImageCentre) {
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return windows[a].centre_offset_px < windows[b].centre_offset_px;
    });
  }
  return order;
}

}  // namespace mcdt::geometry
