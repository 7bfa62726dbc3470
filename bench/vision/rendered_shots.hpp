#pragma once
// Shared by the rendered-frame programs (recall_bench, detector_noise_bench): the
// reference camera at any resolution, hog_people with a chosen input height, the two
// vtest.avi person renderers, and one "shot": a camera 8 m up looking at a person at a
// given horizontal distance, with the true box as sim_world draws it (head/feet rows,
// 0.45 m shoulders side-on).
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <mcdt/detector.hpp>
#include <mcdt/geometry/pinhole.hpp>
#include <mcdt/vision/render.hpp>

#include "hog_people.hpp"

namespace mcdt::benchvision {

/// The reference camera (f = 1470.33 px at 2040 px width) scaled to w x h.
inline geometry::CameraIntrinsics reference_camera(int w, int h) {
  geometry::CameraIntrinsics K;
  K.width = w;
  K.height = h;
  K.fx = K.fy = 1470.33 * w / 2040.0;
  K.cx = 0.5 * w - 0.5;
  K.cy = 0.5 * h - 0.5;
  return K;
}

class Hog : public vision::HogPeople {
 public:
  explicit Hog(int input_height) {
    Params p;
    for (const ParamSpec& s : vision::HogPeople::params()) p.set(s.name, *s.default_value);
    p.set("input_height", std::int64_t{input_height});
    (void)open(p, {});
  }
};

/// The two vtest.avi walkers; empty (with a message on stderr) when vtest.avi or a
/// renderer is missing.
inline std::vector<vision::SceneRenderer> vtest_renderers() {
  std::vector<vision::SceneRenderer> out;
  const std::string vtest = vision::find_vtest_avi();
  if (vtest.empty()) return out;
  for (auto sp : {vision::PersonSprite::kVtest0, vision::PersonSprite::kVtest1}) {
    vision::SceneRenderer::Options o;
    o.ground.seed = 11;
    o.sprite = sp;
    o.vtest_path = vtest;
    auto r = vision::SceneRenderer::create(o);
    if (!r) {
      std::fprintf(stderr, "%s\n", r.status().to_string().c_str());
      return {};
    }
    out.push_back(std::move(*r));
  }
  return out;
}

struct Shot {
  vision::RenderResult frame;
  Box truth;
  geometry::Pose pose;
  geometry::CameraMount mount;
  Eigen::Vector3d centroid;
};

/// Shot `i` (of `shots`) at horizontal distance `d`: bearing, ground place, person height
/// 1.60-1.85 m, a few degrees of aim jitter and the sprite vary with i and `salt`.
inline std::optional<Shot> render_shot(const std::vector<vision::SceneRenderer>& renderers,
                                       const geometry::CameraIntrinsics& K, double d, int i, int shots,
                                       int salt) {
  Shot s;
  const double yaw = 2 * M_PI * i / shots + 0.1 * std::sin(7.0 * i);
  const double height = 1.60 + 0.25 * std::fmod(0.37 * i + 0.11 * salt, 1.0);
  const Eigen::Vector3d feet(17.3 + 3.1 * i, -11.7 + 1.9 * i, 0);
  const Eigen::Vector3d dir(std::cos(yaw), std::sin(yaw), 0);
  s.pose.position = feet - d * dir;
  s.pose.position.z() = 8;
  const double jitter_yaw = 0.08 * std::sin(3.3 * i + salt), jitter_pitch = 0.04 * std::cos(2.1 * i + salt);
  s.pose.rpy = {0, 0, yaw + jitter_yaw};
  s.mount = geometry::CameraMount::pitched_down(std::atan2(8.0 - height / 2, d) + jitter_pitch,
                                                Eigen::Vector3d::Zero());
  vision::RenderPerson person{feet, height};
  cv::setNumThreads(-1);
  auto img = renderers[std::size_t(i) % renderers.size()].render(K, s.pose, s.mount, &person);
  cv::setNumThreads(1);
  if (!img || !img->person_drawn) return std::nullopt;
  const Eigen::Vector3d cam = geometry::camera_in_world(s.pose, s.mount).t;
  s.centroid = feet + Eigen::Vector3d(0, 0, height / 2);
  Eigen::Vector3d side(-(s.centroid.y() - cam.y()), s.centroid.x() - cam.x(), 0);
  side.normalize();
  auto pl = geometry::project_world_point(K, s.pose, s.mount, s.centroid + side * 0.225);
  auto pr = geometry::project_world_point(K, s.pose, s.mount, s.centroid - side * 0.225);
  if (!pl || !pr) return std::nullopt;
  const double hw = 0.5 * std::abs(pl->pixel.x() - pr->pixel.x());
  s.truth = Box{img->centre_u - hw, img->head_v, img->centre_u + hw, img->feet_v};
  s.frame = std::move(*img);
  return s;
}

}  // namespace mcdt::benchvision
