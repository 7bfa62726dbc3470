// Per-frame cost of the three search strategies at four camera resolutions.
//
//   active  : the paper's active ROI (geometry::compute_active_roi from the predicted
//             person) -> crop -> resize to the detector input -> detect -> map back
//   whole   : the whole frame resized to the detector input (the "No AS-ROI" baseline)
//   tiled   : native-resolution tiles of the detector input size, overlap 0.2, plus a
//             whole-frame pass, merged by NMS (the exhaustive, SAHI-style baseline)
//
// Detectors: `stub` (a fixed-cost stand-in that reads its 300x300 input once: what is
// left is the path's own cost) and `hog` (hog_people, input height 256). The time spent
// inside detect() is measured and reported as det_ms, the rest as own_ms (both thread
// CPU time per frame; the "CPU" column is the total).
// The scene is the same at every resolution: reference camera (f = 1470.33 px at 2040 px
// width, scaled with the width), 8 m altitude, 45 deg down, person 8 m ahead.
//
// Single-threaded OpenCV (cv::setNumThreads(1)) so figures compare across machines.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <mcdt/detector.hpp>
#include <mcdt/geometry/active_roi.hpp>
#include <mcdt/vision/roi_crop.hpp>
#include <mcdt/vision/tiling.hpp>

#include "cpu_time.hpp"
#include "hog_people.hpp"
#include "nanodet_detector.hpp"

namespace {

using mcdt::benchvision::cpu_now;

using namespace mcdt;

/// Thread CPU time, s: immune to the other processes of a shared machine (OpenCV runs
/// single-threaded here, so the thread's time is all the work).
const cv::Size kRes[] = {{640, 480}, {2040, 1086}, {3840, 2160}, {7680, 4320}};

const cv::Mat& frame(int r) {
  static std::map<int, cv::Mat> cache;
  auto it = cache.find(r);
  if (it != cache.end()) return it->second;
  cv::Mat img(kRes[r], CV_8UC3);
  cv::RNG rng(42 + r);
  // Smooth texture (like ground), not white noise: HOG sees gradients as in real images.
  cv::Mat small(std::max(1, kRes[r].height / 8), std::max(1, kRes[r].width / 8), CV_8UC3);
  rng.fill(small, cv::RNG::UNIFORM, 0, 255);
  cv::resize(small, img, kRes[r], 0, 0, cv::INTER_LINEAR);
  return cache.emplace(r, img).first->second;
}

geometry::CameraIntrinsics camera(cv::Size s) {
  geometry::CameraIntrinsics K;
  K.width = s.width;
  K.height = s.height;
  K.fx = K.fy = 1470.33 * s.width / 2040.0;
  K.cx = 0.5 * s.width - 0.5;
  K.cy = 0.5 * s.height - 0.5;
  return K;
}

/// Times its own detect() calls; the stub reads every input pixel once and returns one box.
template <class Base>
class Timed : public Base {
 public:
  using Base::Base;
  Result<std::vector<Box>> detect(const cv::Mat& input) override {
    const double t0 = cpu_now();
    auto r = Base::detect(input);
    det_s += cpu_now() - t0;
    ++calls;
    return r;
  }
  double det_s = 0;
  long calls = 0;
};

class Stub : public Detector {
 public:
  vision::ResizeSpec input_spec() const override { return {300, 300, vision::Fit::kStretch}; }
  Result<std::vector<Box>> detect(const cv::Mat& input) override {
    benchmark::DoNotOptimize(cv::sum(input)[0]);
    Box b;
    b.left = 100, b.top = 50, b.right = 150, b.bottom = 250, b.score = 0.9f, b.class_id = 15;
    return std::vector<Box>{b};
  }
};

class Hog : public vision::HogPeople {
 public:
  Hog() {
    Params p;
    for (const ParamSpec& s : vision::HogPeople::params()) p.set(s.name, *s.default_value);
    (void)open(p, {});
  }
};

enum Mode { kActive, kWhole, kTiled };

template <class D>
void run_path(benchmark::State& state, Mode mode, cv::Size tile, vision::Interpolation interp) {
  cv::setNumThreads(1);
  const int r = int(state.range(0));
  const cv::Mat& img = frame(r);
  const auto K = camera(img.size());
  geometry::PoseWithCovariance robot;
  robot.pose.position = {0, 0, 8};
  robot.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-4, 1e-4, 1e-4;
  const auto mount = geometry::CameraMount::reference();
  const Eigen::Vector3d person(8.0, 0.0, 0.85);
  const Eigen::Matrix3d P = Eigen::Vector3d(0.3, 0.3, 0.05).asDiagonal();
  Timed<D> det;
  DetectorRunOptions opts;
  opts.interpolation = interp;
  double roi_px = 0;
  long frames = 0;
  double cpu_s = 0;
  for (auto _ : state) {
    const double t0 = cpu_now();
    std::vector<RegionOfInterest> regions;
    if (mode == kActive) {
      auto roi = geometry::compute_active_roi(K, robot, mount, person, P);
      if (!roi) state.SkipWithError(roi.status().message().c_str());
      const auto& q = roi->rect;
      regions.push_back({q.x, q.y, q.width, q.height, RegionOfInterest::Origin::kTrack});
      roi_px = q.width * q.height;
    } else if (mode == kTiled) {
      auto tiles = vision::tile_image(img.cols, img.rows, {tile.width, tile.height, 0.2});
      regions = std::move(*tiles);
      regions.push_back(vision::whole_image_roi(img.size()));
    }
    auto res = run_detector(det, img, "bgr8", regions, opts);
    if (!res) state.SkipWithError(res.status().message().c_str());
    benchmark::DoNotOptimize(res->detections.boxes.data());
    cpu_s += cpu_now() - t0;
    ++frames;
  }
  state.counters["own_ms"] = benchmark::Counter(1e3 * (cpu_s - det.det_s) / frames);
  state.counters["calls"] = benchmark::Counter(double(det.calls) / frames);
  state.counters["det_ms"] = benchmark::Counter(1e3 * det.det_s / frames);
  state.counters["roi_kpx"] = benchmark::Counter(roi_px / 1e3);
  state.SetLabel(std::to_string(img.cols) + "x" + std::to_string(img.rows));
}

void Args(benchmark::internal::Benchmark* b) {
  for (int r = 0; r < 4; ++r) b->Arg(r);
  b->Unit(benchmark::kMillisecond);
}

// Stub detector: own cost of each path.
void BM_Stub_Active(benchmark::State& s) { run_path<Stub>(s, kActive, {300, 300}, vision::Interpolation::kLinear); }
void BM_Stub_ActiveArea(benchmark::State& s) { run_path<Stub>(s, kActive, {300, 300}, vision::Interpolation::kArea); }
void BM_Stub_ActivePyr(benchmark::State& s) { run_path<Stub>(s, kActive, {300, 300}, vision::Interpolation::kPyrLinear); }
void BM_Stub_Whole(benchmark::State& s) { run_path<Stub>(s, kWhole, {300, 300}, vision::Interpolation::kLinear); }
void BM_Stub_Tiled(benchmark::State& s) { run_path<Stub>(s, kTiled, {300, 300}, vision::Interpolation::kLinear); }
BENCHMARK(BM_Stub_Active)->Apply(Args)->MinTime(0.3);
BENCHMARK(BM_Stub_ActiveArea)->Apply(Args)->MinTime(0.3);
BENCHMARK(BM_Stub_ActivePyr)->Apply(Args)->MinTime(0.3);
BENCHMARK(BM_Stub_Whole)->Apply(Args)->MinTime(0.3);
BENCHMARK(BM_Stub_Tiled)->Apply(Args)->MinTime(0.3);

// hog_people (input height 256; tiles 341x256 = its native 4:3 input).
void BM_Hog_Active(benchmark::State& s) { run_path<Hog>(s, kActive, {341, 256}, vision::Interpolation::kLinear); }
void BM_Hog_Whole(benchmark::State& s) { run_path<Hog>(s, kWhole, {341, 256}, vision::Interpolation::kLinear); }
void BM_Hog_Tiled(benchmark::State& s) { run_path<Hog>(s, kTiled, {341, 256}, vision::Interpolation::kLinear); }
BENCHMARK(BM_Hog_Active)->Apply(Args)->MinTime(0.5);
BENCHMARK(BM_Hog_Whole)->Apply(Args)->MinTime(0.5);
BENCHMARK(BM_Hog_Tiled)->Apply(Args)->Iterations(1);

// NanoDet (opencv_dnn, model from scripts/fetch_nanodet.sh): 416x416 input, 416x416 tiles.
template <Mode M>
void BM_NanoDet(benchmark::State& s) {
  if (!std::filesystem::exists(vision::nanodet_onnx_path())) {
    s.SkipWithError(("no NanoDet model at " + vision::nanodet_onnx_path() + ": run scripts/fetch_nanodet.sh").c_str());
    return;
  }
  run_path<benchvision::NanoDet>(s, M, {416, 416}, vision::Interpolation::kLinear);
}
BENCHMARK_TEMPLATE(BM_NanoDet, kActive)->Apply(Args)->MinTime(1.0);
BENCHMARK_TEMPLATE(BM_NanoDet, kWhole)->Apply(Args)->MinTime(1.0);
BENCHMARK_TEMPLATE(BM_NanoDet, kTiled)->Apply(Args)->Iterations(1);

// The pieces of the active path: the ROI geometry, and crop + resize alone per
// interpolation (ROI of the active path at each resolution -> 300x300).
RegionOfInterest active_roi(const cv::Mat& img) {
  geometry::PoseWithCovariance robot;
  robot.pose.position = {0, 0, 8};
  robot.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-4, 1e-4, 1e-4;
  auto roi = geometry::compute_active_roi(camera(img.size()), robot, geometry::CameraMount::reference(),
                                          Eigen::Vector3d(8.0, 0.0, 0.85),
                                          Eigen::Vector3d(0.3, 0.3, 0.05).asDiagonal().toDenseMatrix());
  return {roi->rect.x, roi->rect.y, roi->rect.width, roi->rect.height, RegionOfInterest::Origin::kTrack};
}

void BM_RoiGeometry(benchmark::State& state) {
  const cv::Mat& img = frame(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(active_roi(img).x);
  state.SetLabel(std::to_string(img.cols) + "x" + std::to_string(img.rows));
}
BENCHMARK(BM_RoiGeometry)->Apply(Args)->MinTime(0.2);

void crop(benchmark::State& state, vision::Interpolation interp, bool whole) {
  cv::setNumThreads(1);
  const cv::Mat& img = frame(int(state.range(0)));
  const RegionOfInterest roi = whole ? vision::whole_image_roi(img.size()) : active_roi(img);
  vision::ResizeSpec spec{300, 300, vision::Fit::kStretch, interp};
  for (auto _ : state) {
    auto c = vision::crop_and_resize(img, roi, spec);
    benchmark::DoNotOptimize(c->input.data);
  }
  state.counters["src_kpx"] = roi.width * roi.height / 1e3;
  state.SetLabel(std::to_string(img.cols) + "x" + std::to_string(img.rows));
}
void BM_CropActive_Linear(benchmark::State& s) { crop(s, vision::Interpolation::kLinear, false); }
void BM_CropActive_Nearest(benchmark::State& s) { crop(s, vision::Interpolation::kNearest, false); }
void BM_CropActive_Area(benchmark::State& s) { crop(s, vision::Interpolation::kArea, false); }
void BM_CropActive_PyrLinear(benchmark::State& s) { crop(s, vision::Interpolation::kPyrLinear, false); }
void BM_CropWhole_Linear(benchmark::State& s) { crop(s, vision::Interpolation::kLinear, true); }
void BM_CropWhole_Area(benchmark::State& s) { crop(s, vision::Interpolation::kArea, true); }
// A sampler whose cost follows only the output: cv::remap with the ROI's bilinear maps
// (built per frame, as a changing ROI needs), 4 taps per output pixel at INTER_LINEAR's
// sample centres. Measures what a scale-flat alternative to cv::resize costs.
void BM_CropActive_Remap(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat& img = frame(int(state.range(0)));
  const RegionOfInterest roi = active_roi(img);
  const cv::Rect r(int(roi.x), int(roi.y), int(roi.width), int(roi.height));
  cv::Mat mx(300, 300, CV_32FC1), my(300, 300, CV_32FC1), m1, m2, out(300, 300, CV_8UC3);
  for (auto _ : state) {
    const float sx = float(r.width) / 300.f, sy = float(r.height) / 300.f;
    for (int y = 0; y < 300; ++y) {
      float* px = mx.ptr<float>(y);
      float* py = my.ptr<float>(y);
      for (int x = 0; x < 300; ++x) {
        px[x] = (x + 0.5f) * sx - 0.5f;
        py[x] = (y + 0.5f) * sy - 0.5f;
      }
    }
    cv::convertMaps(mx, my, m1, m2, CV_16SC2);
    cv::remap(img(r), out, m1, m2, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    benchmark::DoNotOptimize(out.data);
  }
  state.counters["src_kpx"] = roi.width * roi.height / 1e3;
  state.SetLabel(std::to_string(img.cols) + "x" + std::to_string(img.rows));
}
BENCHMARK(BM_CropActive_Remap)->Apply(Args)->MinTime(0.2);
BENCHMARK(BM_CropActive_Linear)->Apply(Args)->MinTime(0.2);
BENCHMARK(BM_CropActive_Nearest)->Apply(Args)->MinTime(0.2);
BENCHMARK(BM_CropActive_Area)->Apply(Args)->MinTime(0.2);
BENCHMARK(BM_CropActive_PyrLinear)->Apply(Args)->MinTime(0.2);
BENCHMARK(BM_CropWhole_Linear)->Apply(Args)->MinTime(0.2);
BENCHMARK(BM_CropWhole_Area)->Apply(Args)->MinTime(0.2);

}  // namespace

BENCHMARK_MAIN();
