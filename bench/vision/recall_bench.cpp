// Recall of hog_people on rendered far persons: active ROI vs whole frame vs tiled.
//
// Scene (vision/render.hpp): camera 8 m up, pitched to look at the person's middle
// (plus a few degrees of aim jitter so the person is not always at the centre), person
// at a horizontal distance of 8 .. 40 m; 20 shots per distance (bearing around the person,
// ground position, person height 1.60 - 1.85 m and the two vtest.avi walkers varied),
// reference camera f = 1470.33 px at 2040 px width, scaled with the width.
//
// Paths (all hog_people with its defaults, input height 256, via run_detector):
//   active_ks : geometry::compute_active_roi around the TRUE centroid with the paper's
//               k = 3 sigma margins (horizontal variance 0.3 m^2, pose covariance of the
//               sim), 4:3, clamped: what the tracker would ask for with a good track
//   active_2h : the true box grown to 2x the person's height, 4:3, clamped
//   whole     : the whole frame shrunk to 256 px height (the paper's "No AS-ROI")
//   tiled     : native tiles of HOG's input (341x256 for input height 256), overlap 0.2, plus a whole-frame pass, NMS-merged
//               (plugins/roi_policy/tiled with HOG's native input). For recall only the
//               tiles overlapping the true box and the whole pass are run: boxes are cut
//               to their tile, so other tiles cannot create or suppress a match (NMS is
//               per class and needs overlap), and the recall is the same as with every
//               tile. The per-frame cost is measured on full tilings (2 frames per size).
//
// A person counts as found when a box has IoU >= 0.5 with the true box (head/feet
// rows, 0.45 m shoulders as sim_world). Times: thread CPU per frame, cv::setNumThreads(1).
//
//   build-vis/bin/mcdt_recall_bench [--shots 20] [--input-height 256] [--dump DIR]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <mcdt/detector.hpp>
#include <mcdt/geometry/active_roi.hpp>
#include <mcdt/geometry/pinhole.hpp>
#include <mcdt/vision/boxes.hpp>
#include <mcdt/vision/render.hpp>
#include <mcdt/vision/roi_crop.hpp>
#include <mcdt/vision/tiling.hpp>

#include "progress.hpp"
#include "rendered_shots.hpp"

namespace {

using namespace mcdt;
using benchvision::Hog;
using benchvision::reference_camera;

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Tally {
  int hits = 0, frames = 0, fps = 0;
  double cpu_s = 0;
  int calls = 0;
};

enum Path { kActiveKs, kActive2h, kWhole, kTiled, kPaths };
const char* kPathName[] = {"active_ks", "active_2h", "whole", "tiled"};

RegionOfInterest clamp_43(double cu, double cv, double h, cv::Size img) {
  h = std::min(h, double(img.height));
  double w = std::min(h * 4.0 / 3.0, double(img.width));
  double x = std::clamp(cu - w / 2, 0.0, img.width - w), y = std::clamp(cv - h / 2, 0.0, img.height - h);
  return {x, y, w, h, RegionOfInterest::Origin::kTrack};
}

bool overlaps(const RegionOfInterest& r, const Box& b) {
  return r.x < b.right && b.left < r.x + r.width && r.y < b.bottom && b.top < r.y + r.height;
}

}  // namespace

int main(int argc, char** argv) {
  int shots = 20, input_height = 256;
  std::string dump;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--shots") && i + 1 < argc) shots = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--dump") && i + 1 < argc) dump = argv[++i];
    else if (!std::strcmp(argv[i], "--input-height") && i + 1 < argc) input_height = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--shots N] [--input-height PX] [--dump DIR]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<vision::SceneRenderer> renderers = benchvision::vtest_renderers();
  if (renderers.empty()) {
    std::printf("SKIP: vtest.avi not found (apt install opencv-doc): no person HOG can recognise\n");
    return 0;
  }
  const cv::Size sizes[] = {{2040, 1086}, {3840, 2160}};
  const double dists[] = {8, 12, 16, 24, 32, 40};
  Hog hog(input_height);
  std::map<std::pair<int, int>, Tally> tally[kPaths];  // (size, dist) -> per path
  std::map<std::pair<int, int>, double> person_px, render_ms, ks_fraction;
  // Native tiles of the detector's input size (341x256 with the default input height).
  const vision::TilingOptions tiling{int(std::lround(input_height * 4.0 / 3.0)), input_height, 0.2};

  mcdt::cli::ProgressLine progress(isatty(fileno(stderr)) != 0);  // on a terminal only
  for (int si = 0; si < 2; ++si) {
    const auto K = reference_camera(sizes[si].width, sizes[si].height);
    auto tiles = vision::tile_image(K.width, K.height, tiling);
    for (int di = 0; di < 6; ++di) {
      const double d = dists[di];
      for (int i = 0; i < shots; ++i) {
        progress.update(double((si * 6 + di) * shots + i), double(2 * 6 * shots), "shots");
        auto shot = benchvision::render_shot(renderers, K, d, i, shots, di);
        if (!shot) {
          std::fprintf(stderr, "render failed at %g m shot %d\n", d, i);
          return 1;
        }
        const vision::RenderResult* img = &shot->frame;
        const geometry::Pose& pose = shot->pose;
        const geometry::CameraMount& mount = shot->mount;
        const Eigen::Vector3d& centroid = shot->centroid;
        render_ms[{si, di}] += img->render_ms / shots;
        const Box truth = shot->truth;
        const double h_px = truth.height();
        person_px[{si, di}] += h_px / shots;
        if (!dump.empty() && i == 0)
          cv::imwrite(dump + "/render_" + std::to_string(K.width) + "_" + std::to_string(int(d)) + "m.jpg",
                      img->image);

        geometry::PoseWithCovariance robot;
        robot.pose = pose;
        robot.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-4, 1e-4, 1e-4;
        for (int p = 0; p < kPaths; ++p) {
          std::vector<RegionOfInterest> regions;
          const double t0 = cpu_now();
          if (p == kActiveKs) {
            auto roi = geometry::compute_active_roi(K, robot, mount, centroid,
                                                    Eigen::Vector3d(0.3, 0.3, 0.05).asDiagonal());
            if (roi) ks_fraction[{si, di}] += h_px / roi->rect.height / shots;
            if (roi && !roi->use_whole_image())
              regions.push_back({roi->rect.x, roi->rect.y, roi->rect.width, roi->rect.height,
                                 RegionOfInterest::Origin::kTrack});
          } else if (p == kActive2h) {
            regions.push_back(clamp_43(img->centre_u, 0.5 * (truth.top + truth.bottom), 2 * h_px, img->image.size()));
          } else if (p == kTiled) {
            for (const auto& t : *tiles)
              if (overlaps(t, truth)) regions.push_back(t);
            regions.push_back(vision::whole_image_roi(img->image.size()));
          }
          auto res = run_detector(hog, img->image, "bgr8", regions);
          Tally& t = tally[p][{si, di}];
          t.cpu_s += cpu_now() - t0;
          ++t.frames;
          if (!res) continue;
          t.calls += res->detector_calls;
          bool hit = false;
          for (const Box& b : res->detections.boxes) {
            if (vision::iou(b, truth) >= 0.5) hit = true;
            else ++t.fps;
          }
          if (hit) ++t.hits;
        }
      }
    }
  }
  progress.finish();
  // Full tiling cost (every tile + the whole pass) on 2 frames per size.
  double tiled_full_ms[2] = {0, 0};
  int tiled_full_calls[2] = {0, 0};
  for (int si = 0; si < 2; ++si) {
    const auto K = reference_camera(sizes[si].width, sizes[si].height);
    auto tiles = vision::tile_image(K.width, K.height, tiling);
    std::vector<RegionOfInterest> regions = *tiles;
    regions.push_back(vision::whole_image_roi({K.width, K.height}));
    for (int rep = 0; rep < 2; ++rep) {
      geometry::Pose pose;
      pose.position = {0, 0, 8};
      pose.rpy = {0, 0, 0.5 * rep};
      const auto mount = geometry::CameraMount::pitched_down(std::atan2(7.15, 12.0), Eigen::Vector3d::Zero());
      vision::RenderPerson person{Eigen::Vector3d(12 * std::cos(0.5 * rep), 12 * std::sin(0.5 * rep), 0), 1.7};
      cv::setNumThreads(-1);
      auto img = renderers[0].render(K, pose, mount, &person);
      cv::setNumThreads(1);
      const double t0 = cpu_now();
      auto res = run_detector(hog, img->image, "bgr8", regions);
      tiled_full_ms[si] += 1e3 * (cpu_now() - t0) / 2;
      tiled_full_calls[si] = res ? res->detector_calls : 0;
    }
  }

  std::printf("\nhog_people (input_height %d) recall (IoU >= 0.5), %d shots per distance; person = mean true box "
              "height, px\n\n", input_height, shots);
  for (int si = 0; si < 2; ++si) {
    std::printf("%dx%d (render %.0f ms/frame on 2 threads)\n\n", sizes[si].width, sizes[si].height,
                render_ms[{si, 0}]);
    std::printf("| distance | person px | person / k-sigma ROI height |");
    for (int p = 0; p < kPaths; ++p) std::printf(" %s |", kPathName[p]);
    std::printf("\n|---|---|---|");
    for (int p = 0; p < kPaths; ++p) std::printf("---|");
    std::printf("\n");
    for (int di = 0; di < 6; ++di) {
      std::printf("| %g m | %.0f | %.2f |", dists[di], person_px[{si, di}], ks_fraction[{si, di}]);
      for (int p = 0; p < kPaths; ++p) {
        const Tally& t = tally[p][{si, di}];
        std::printf(" %.2f (%d/%d) |", double(t.hits) / t.frames, t.hits, t.frames);
      }
      std::printf("\n");
    }
    std::printf("\n| path | CPU ms/frame | detector calls/frame | false positives/frame |\n|---|---|---|---|\n");
    for (int p = 0; p < kPaths; ++p) {
      double cpu = 0, calls = 0, fps = 0;
      int frames = 0;
      for (int di = 0; di < 6; ++di) {
        const Tally& t = tally[p][{si, di}];
        cpu += t.cpu_s, calls += t.calls, fps += t.fps, frames += t.frames;
      }
      if (p == kTiled)
        std::printf("| tiled (all %d tiles + whole) | %.0f | %d | n/a (only overlapping tiles run) |\n",
                    tiled_full_calls[si] - 1, tiled_full_ms[si], tiled_full_calls[si]);
      else
        std::printf("| %s | %.1f | %.2f | %.2f |\n", kPathName[p], 1e3 * cpu / frames, calls / frames, fps / frames);
    }
    std::printf("\n");
  }
  return 0;
}
