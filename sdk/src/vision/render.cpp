#include "mcdt/vision/render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "mcdt/geometry/pinhole.hpp"

namespace mcdt::vision {

namespace {

// Colours, BGR.
const cv::Vec3f kSkyHorizon(240, 212, 182);  // pale blue: B > G at the horizon (tests rely on it)
const cv::Vec3f kSkyZenith(205, 140, 85);
const cv::Vec3f kHaze(160, 172, 158);        // greyish green: G > B (ground side of the horizon)

/// Periodic smooth noise in [-1, 1], n x n cells upsampled to `size` x `size`.
cv::Mat periodic_noise(cv::RNG& rng, int cells, int size) {
  cv::Mat small(cells, cells, CV_32F);
  rng.fill(small, cv::RNG::UNIFORM, -1.0, 1.0);
  if (cells == size) return small;
  const int k = size / cells;
  cv::Mat padded, big;
  cv::copyMakeBorder(small, padded, 2, 2, 2, 2, cv::BORDER_WRAP);
  cv::resize(padded, big, cv::Size((cells + 4) * k, (cells + 4) * k), 0, 0, cv::INTER_CUBIC);
  return big(cv::Rect(2 * k, 2 * k, size, size)).clone();
}

/// A hand-chosen pedestrian in vtest.avi: frame, crop rectangle.
struct VtestCut {
  int frame;
  cv::Rect rect;
};
VtestCut vtest_cut(PersonSprite which) {
  if (which == PersonSprite::kVtest1) return {0, cv::Rect(240, 205, 56, 115)};
  return {200, cv::Rect(596, 250, 72, 130)};
}

/// head_row / feet_row: the top and bottom edges of the rows where alpha reaches 0.5.
void set_extent_from_alpha(Sprite& s) {
  int top = -1, bottom = -1;
  for (int y = 0; y < s.alpha.rows; ++y) {
    double mx = 0;
    cv::minMaxLoc(s.alpha.row(y), nullptr, &mx);
    if (mx >= 0.5) {
      if (top < 0) top = y;
      bottom = y;
    }
  }
  s.head_row = std::max(top, 0);
  s.feet_row = std::max(bottom + 1, int(s.head_row) + 1);
}

}  // namespace

const char* to_string(PersonSprite s) {
  switch (s) {
    case PersonSprite::kAuto: return "auto";
    case PersonSprite::kVtest0: return "vtest0";
    case PersonSprite::kVtest1: return "vtest1";
    case PersonSprite::kSilhouette: return "silhouette";
  }
  return "?";
}

Result<PersonSprite> parse_person_sprite(const std::string& name) {
  for (auto s : {PersonSprite::kAuto, PersonSprite::kVtest0, PersonSprite::kVtest1, PersonSprite::kSilhouette})
    if (name == to_string(s)) return s;
  return InvalidArgument("unknown person sprite '" + name + "': expected auto, vtest0, vtest1 or silhouette");
}

std::string find_vtest_avi() {
  auto readable = [](const std::string& p) { return !p.empty() && std::ifstream(p).good(); };
  if (const char* env = std::getenv("MCDT_VTEST_AVI"); env && readable(env)) return env;
  const std::string debian = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  return readable(debian) ? debian : std::string();
}

Result<Sprite> load_vtest_sprite(PersonSprite which, const std::string& vtest_path) {
  if (which != PersonSprite::kVtest0 && which != PersonSprite::kVtest1)
    return InvalidArgument("load_vtest_sprite: expected vtest0 or vtest1");
  const VtestCut cut = vtest_cut(which);
  cv::VideoCapture cap(vtest_path);
  if (vtest_path.empty() || !cap.isOpened())
    return NotFound("cannot open vtest.avi ('" + vtest_path + "'); install Debian's opencv-doc");
  // The target frame and 20 frames (every 40th) for the median background of the crop.
  std::vector<cv::Mat> background;
  cv::Mat target, f;
  for (int i = 0; i <= 760; ++i) {
    const bool want = (i % 40 == 0) || i == cut.frame;
    if (!want) {
      if (!cap.grab()) break;
      continue;
    }
    if (!cap.read(f)) break;
    if (f.cols < cut.rect.br().x || f.rows < cut.rect.br().y)
      return InvalidArgument(vtest_path + ": frames are " + std::to_string(f.cols) + "x" + std::to_string(f.rows) +
                             ", not the expected 768x576 vtest.avi");
    if (i % 40 == 0) background.push_back(f(cut.rect).clone());
    if (i == cut.frame) target = f(cut.rect).clone();
  }
  if (target.empty() || background.size() < 5) return InvalidArgument(vtest_path + ": too few frames decoded");
  cv::Mat median(cut.rect.size(), CV_8UC3);
  std::vector<uchar> vals(background.size());
  for (int y = 0; y < median.rows; ++y)
    for (int x = 0; x < median.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        for (std::size_t k = 0; k < background.size(); ++k) vals[k] = background[k].at<cv::Vec3b>(y, x)[c];
        std::nth_element(vals.begin(), vals.begin() + vals.size() / 2, vals.end());
        median.at<cv::Vec3b>(y, x)[c] = vals[vals.size() / 2];
      }
  cv::Mat diff;
  cv::absdiff(target, median, diff);
  std::vector<cv::Mat> ch;
  cv::split(diff, ch);
  cv::Mat mask = cv::max(cv::max(ch[0], ch[1]), ch[2]) > 30;
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids);
  if (n < 2) return InvalidArgument(vtest_path + ": no foreground found at the person's place");
  int best = 1;
  for (int k = 2; k < n; ++k)
    if (stats.at<int>(k, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = k;
  mask = labels == best;
  Sprite s;
  s.bgr = target;
  mask.convertTo(s.alpha, CV_32F, 1.0 / 255.0);
  cv::GaussianBlur(s.alpha, s.alpha, cv::Size(3, 3), 0.8);
  set_extent_from_alpha(s);
  s.centre_col = centroids.at<double>(best, 0) + 0.5;
  s.source = "vtest.avi frame " + std::to_string(cut.frame) + " (" + std::to_string(cut.rect.x) + "," +
             std::to_string(cut.rect.y) + " " + std::to_string(cut.rect.width) + "x" +
             std::to_string(cut.rect.height) + ")";
  return s;
}

Sprite silhouette_sprite() {
  cv::Mat mask = cv::Mat::zeros(140, 60, CV_8U);
  cv::circle(mask, {30, 15}, 10, 255, cv::FILLED, cv::LINE_AA);                                 // head
  cv::ellipse(mask, {30, 52}, {14, 25}, 0, 0, 360, 255, cv::FILLED, cv::LINE_AA);              // torso
  cv::line(mask, {22, 36}, {13, 78}, 255, 7, cv::LINE_AA);                                      // arms
  cv::line(mask, {38, 36}, {47, 78}, 255, 7, cv::LINE_AA);
  cv::line(mask, {25, 70}, {22, 131}, 255, 10, cv::LINE_AA);                                    // legs
  cv::line(mask, {35, 70}, {38, 131}, 255, 10, cv::LINE_AA);
  Sprite s;
  s.bgr = cv::Mat(mask.size(), CV_8UC3, cv::Scalar(45, 40, 40));
  for (int y = 0; y < 70; ++y) s.bgr.row(y).setTo(cv::Scalar(70, 50, 120));  // a red top
  mask.convertTo(s.alpha, CV_32F, 1.0 / 255.0);
  set_extent_from_alpha(s);
  s.centre_col = 30.5;
  s.source = "silhouette";
  return s;
}

cv::Mat make_ground_texture(const GroundTextureOptions& o) {
  const int n = o.tile_px;
  cv::RNG rng(o.seed * 0x9E3779B97F4A7C15ull + 1);
  // Multi-octave brightness noise, a low-frequency "dryness" field, per-texel blades.
  cv::Mat bright = cv::Mat::zeros(n, n, CV_32F);
  const int cells[] = {4, 16, 64, 256};
  const float weight[] = {0.30f, 0.30f, 0.22f, 0.18f};
  for (int i = 0; i < 4; ++i)
    if (cells[i] <= n) bright += weight[i] * periodic_noise(rng, cells[i], n);
  cv::Mat dry = periodic_noise(rng, 8, n);
  cv::Mat path_edge = periodic_noise(rng, 128, n);
  cv::Mat blades(n, n, CV_32F);
  rng.fill(blades, cv::RNG::UNIFORM, -1.0, 1.0);
  cv::Mat tex(n, n, CV_8UC3);
  const double m_per_px = o.tile_metres / n;
  const cv::Vec3f green(55, 125, 70), dry_grass(70, 145, 150), gravel(145, 160, 170);
  for (int y = 0; y < n; ++y) {
    auto* out = tex.ptr<cv::Vec3b>(y);
    const float* b = bright.ptr<float>(y);
    const float* d = dry.ptr<float>(y);
    const float* e = path_edge.ptr<float>(y);
    const float* g = blades.ptr<float>(y);
    const double ym = (y + 0.5) * m_per_px;
    for (int x = 0; x < n; ++x) {
      const double xm = (x + 0.5) * m_per_px;
      const double fx = std::fmod(xm, o.path_spacing), fy = std::fmod(ym, o.path_spacing);
      const double dist = std::min(std::min(fx, o.path_spacing - fx), std::min(fy, o.path_spacing - fy));
      const double half = 0.5 * o.path_width * (1.0 + 0.15 * e[x]);
      cv::Vec3f c;
      if (dist < half) {
        c = gravel * (0.85f + 0.15f * b[x] + 0.12f * g[x]);
      } else {
        const float w = std::clamp(0.5f + 0.6f * d[x], 0.f, 1.f);
        c = (green * (1 - w) + dry_grass * w * 0.8f) * (0.8f + 0.35f * b[x] + 0.18f * g[x]);
      }
      for (int k = 0; k < 3; ++k) out[x][k] = cv::saturate_cast<uchar>(c[k]);
    }
  }
  return tex;
}

std::optional<double> horizon_row(const geometry::CameraIntrinsics& K, const geometry::Pose& pose,
                                  const geometry::CameraMount& mount, double u) {
  // World z of the ray (x, y, 1) = r0 x + r1 y + r2 with r = third row of R_WC.
  const Eigen::Matrix3d R = geometry::camera_in_world(pose, mount).R;
  const double x = (u - K.cx) / K.fx;
  const double a = R(2, 1) / K.fy;
  if (std::abs(a) < 1e-12) return std::nullopt;
  // R(2,0) x + R(2,1) (v - cy)/fy + R(2,2) = 0
  return K.cy - (R(2, 0) * x + R(2, 2)) / a;
}

Result<SceneRenderer> SceneRenderer::create(const Options& o) {
  const int n = o.ground.tile_px;
  if (n < 64 || (n & (n - 1)) != 0) return InvalidArgument("ground.tile_px must be a power of two >= 64");
  if (!(o.ground.tile_metres > 0) || !(o.ground.path_spacing > 0) || !(o.ground.path_width >= 0))
    return InvalidArgument("ground: tile_metres and path_spacing must be > 0, path_width >= 0");
  const double k = o.ground.tile_metres / o.ground.path_spacing;
  if (std::abs(k - std::round(k)) > 1e-9) return InvalidArgument("ground.path_spacing must divide tile_metres");
  if (!(o.haze_distance > 0)) return InvalidArgument("haze_distance must be > 0");
  SceneRenderer r;
  r.options_ = o;
  auto mips = std::make_shared<std::vector<cv::Mat>>();
  mips->push_back(make_ground_texture(o.ground));
  while (mips->back().cols > 4) {
    cv::Mat half;
    cv::resize(mips->back(), half, cv::Size(mips->back().cols / 2, mips->back().rows / 2), 0, 0, cv::INTER_AREA);
    mips->push_back(half);
  }
  r.mips_ = mips;
  if (o.sprite == PersonSprite::kSilhouette) {
    r.sprite_ = std::make_shared<Sprite>(silhouette_sprite());
  } else {
    const std::string path = o.vtest_path.empty() ? find_vtest_avi() : o.vtest_path;
    const PersonSprite which = o.sprite == PersonSprite::kAuto ? PersonSprite::kVtest0 : o.sprite;
    auto s = load_vtest_sprite(which, path);
    if (s) {
      r.sprite_ = std::make_shared<Sprite>(std::move(*s));
      r.from_video_ = true;
    } else if (o.sprite == PersonSprite::kAuto) {
      r.sprite_ = std::make_shared<Sprite>(silhouette_sprite());
    } else {
      return s.status();
    }
  }
  return r;
}

Result<RenderResult> SceneRenderer::render(const geometry::CameraIntrinsics& K, const geometry::Pose& pose,
                                           const geometry::CameraMount& mount, const RenderPerson* person) const {
  const auto t0 = std::chrono::steady_clock::now();
  MCDT_RETURN_IF_ERROR(K.validate().with_context("render: intrinsics"));
  MCDT_RETURN_IF_ERROR(mount.validate().with_context("render: mount"));
  if (!pose.position.allFinite() || !pose.rpy.allFinite()) return InvalidArgument("render: pose is not finite");
  RenderResult out;
  out.image.create(K.height, K.width, CV_8UC3);
  const geometry::RigidTransform T = geometry::camera_in_world(pose, mount);
  const Eigen::Matrix3d R = T.R;
  const Eigen::Vector3d c = T.t;
  const std::vector<cv::Mat>& mips = *mips_;
  const int levels = int(mips.size());
  const double texel_per_m = options_.ground.tile_px / options_.ground.tile_metres;
  const double inv_f = 2.0 / (K.fx + K.fy);
  const double inv_haze = 1.0 / options_.haze_distance;
  const bool distorted = K.has_distortion();

  cv::parallel_for_(cv::Range(0, K.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      auto* px = out.image.ptr<cv::Vec3b>(v);
      // Row ray: d_W = A + u * B for an undistorted camera.
      const Eigen::Vector3d A = R * Eigen::Vector3d(-K.cx / K.fx, (v - K.cy) / K.fy, 1.0);
      const Eigen::Vector3d B = R.col(0) / K.fx;
      for (int u = 0; u < K.width; ++u) {
        Eigen::Vector3d d;
        if (distorted) {
          auto ray = geometry::pixel_to_camera_ray(K, Eigen::Vector2d(u, v));
          d = ray ? Eigen::Vector3d(R * *ray) : Eigen::Vector3d(A + u * B);
        } else {
          d = A + u * B;
        }
        const double len = d.norm();
        const double nz = d.z() / len;  // sine of the elevation
        cv::Vec3f col;
        if (nz < -1e-9 && c.z() > 0) {
          const double t = -c.z() / d.z();
          const double gx = c.x() + t * d.x(), gy = c.y() + t * d.y();
          const double range = t * len;
          // Ground footprint of the pixel: range / f across, / sin(grazing) along depth;
          // mip level from their geometric mean.
          const double texels = range * inv_f * texel_per_m;
          const double q = texels * texels / (-nz);
          int L = q > 1.0 ? int(std::lround(0.5 * std::log2(q))) : 0;
          L = std::min(L, levels - 1);
          const cv::Mat& m = mips[L];
          const int size = m.cols, mask = size - 1;
          const double scale = texel_per_m / double(1 << L);
          const double tx = gx * scale - 0.5, ty = -gy * scale - 0.5;
          const double fx0 = std::floor(tx), fy0 = std::floor(ty);
          const float ax = float(tx - fx0), ay = float(ty - fy0);
          // Wrap into the tile (coordinates may be very large/negative).
          const long long ix = (long long)fx0, iy = (long long)fy0;
          const int x0 = int(ix & mask), x1 = int((ix + 1) & mask);
          const int y0 = int(iy & mask), y1 = int((iy + 1) & mask);
          const cv::Vec3b* r0 = m.ptr<cv::Vec3b>(y0);
          const cv::Vec3b* r1 = m.ptr<cv::Vec3b>(y1);
          const float haze = float(1.0 - std::exp(-range * inv_haze));
          for (int k = 0; k < 3; ++k) {
            const float top = r0[x0][k] + ax * (r0[x1][k] - r0[x0][k]);
            const float bot = r1[x0][k] + ax * (r1[x1][k] - r1[x0][k]);
            const float g = top + ay * (bot - top);
            col[k] = g + haze * (kHaze[k] - g);
          }
        } else {
          const float e = float(std::sqrt(std::max(0.0, nz)));
          col = kSkyHorizon + e * (kSkyZenith - kSkyHorizon);
        }
        px[u] = cv::Vec3b(cv::saturate_cast<uchar>(col[0]), cv::saturate_cast<uchar>(col[1]),
                          cv::saturate_cast<uchar>(col[2]));
      }
    }
  });

  if (person && std::isfinite(person->height) && person->height > 0 && person->feet.allFinite()) {
    const Eigen::Vector3d head = person->feet + Eigen::Vector3d(0, 0, person->height);
    auto ph = geometry::project_world_point(K, pose, mount, head);
    auto pf = geometry::project_world_point(K, pose, mount, person->feet);
    const Sprite& s0 = *sprite_;
    if (ph && pf && pf->pixel.y() > ph->pixel.y()) {
      out.head_v = ph->pixel.y();
      out.feet_v = pf->pixel.y();
      out.centre_u = 0.5 * (ph->pixel.x() + pf->pixel.x());
      const double s = (out.feet_v - out.head_v) / (s0.feet_row - s0.head_row);  // image px per sprite px
      // Prefilter a sprite to be shrunk (area average), then one exact affine warp.
      cv::Mat bgr = s0.bgr, alpha = s0.alpha;
      double sx = 1, sy = 1;
      if (s < 0.8) {
        const cv::Size sz(std::max(1, int(std::lround(s0.bgr.cols * s))), std::max(1, int(std::lround(s0.bgr.rows * s))));
        cv::resize(s0.bgr, bgr, sz, 0, 0, cv::INTER_AREA);
        cv::resize(s0.alpha, alpha, sz, 0, 0, cv::INTER_AREA);
        sx = double(sz.width) / s0.bgr.cols;
        sy = double(sz.height) / s0.bgr.rows;
      }
      const double kx = s / sx, ky = s / sy;  // image px per (resized) sprite px
      const double head_row = s0.head_row * sy, centre_col = s0.centre_col * sx;
      // Image pixel centre (u, v) -> sprite pixel centre coordinates.
      const double mx = 1.0 / kx, my = 1.0 / ky;
      const double bx = (centre_col - 0.5) - out.centre_u * mx;
      const double by = (head_row - 0.5) - out.head_v * my;
      // The sprite's extent in the image.
      const double u_lo = (-0.5 - bx) / mx, u_hi = (bgr.cols - 0.5 - bx) / mx;
      const double v_lo = (-0.5 - by) / my, v_hi = (bgr.rows - 0.5 - by) / my;
      const int x0 = std::max(0, int(std::floor(u_lo)) - 1), x1 = std::min(K.width, int(std::ceil(u_hi)) + 2);
      const int y0 = std::max(0, int(std::floor(v_lo)) - 1), y1 = std::min(K.height, int(std::ceil(v_hi)) + 2);
      if (x1 > x0 && y1 > y0) {
        const cv::Rect patch(x0, y0, x1 - x0, y1 - y0);
        cv::Matx23d M(mx, 0, bx + mx * x0, 0, my, by + my * y0);
        cv::Mat wb, wa;
        cv::warpAffine(bgr, wb, M, patch.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
        cv::warpAffine(alpha, wa, M, patch.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, 0);
        cv::Mat dst = out.image(patch);
        for (int y = 0; y < patch.height; ++y) {
          auto* d = dst.ptr<cv::Vec3b>(y);
          const auto* b = wb.ptr<cv::Vec3b>(y);
          const float* a = wa.ptr<float>(y);
          for (int x = 0; x < patch.width; ++x) {
            if (a[x] <= 0) continue;
            for (int k = 0; k < 3; ++k) d[x][k] = cv::saturate_cast<uchar>(d[x][k] + a[x] * (b[x][k] - d[x][k]));
          }
        }
        out.person_drawn = true;
      }
    }
  }
  out.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace mcdt::vision
