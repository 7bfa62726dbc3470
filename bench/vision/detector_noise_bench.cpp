// hog_people's box noise and detection chance, characterised on rendered frames the way
// the paper characterised SSD300 (Sec. III-D, Table I), with eval::characterize_detector.
//
// Scene: rendered_shots.hpp (camera 8 m up, person at 8 / 12 / 16 / 24 m, vtest.avi
// walkers, 2040x1086 reference camera). Per frame one ROI of 4:3 around the true box,
// the person filling a relative height drawn uniformly from [--rel-min, --rel-max] of it,
// the box placed anywhere in the ROI's central 60 %, clamped to the image. hog_people
// runs on that ROI only (run_detector). Output: the Table I layout over all frames, the
// edge variances per relative-height bin (is the noise relative to the ROI, as the paper
// models it, or to the person?), and the box_to_world parameters.
//
//   build/bin/mcdt_detector_noise [--frames 400] [--input-height 256] [--rel-min 0.3] [--rel-max 0.9]
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include <mcdt/eval/detector_noise.hpp>

#include "progress.hpp"
#include "rendered_shots.hpp"

using namespace mcdt;

int main(int argc, char** argv) {
  int frames = 400, input_height = 256;
  double rel_min = 0.3, rel_max = 0.9;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--input-height") && i + 1 < argc) input_height = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--rel-min") && i + 1 < argc) rel_min = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--rel-max") && i + 1 < argc) rel_max = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--frames N] [--input-height PX] [--rel-min R] [--rel-max R]\n", argv[0]);
      return 2;
    }
  }
  if (frames < 1 || !(rel_min > 0) || !(rel_max > rel_min) || rel_max > 1) {
    std::fprintf(stderr, "need frames >= 1 and 0 < rel-min < rel-max <= 1\n");
    return 2;
  }
  const auto renderers = benchvision::vtest_renderers();
  if (renderers.empty()) {
    std::printf("SKIP: vtest.avi not found (apt install opencv-doc): no person HOG can recognise\n");
    return 0;
  }
  const auto K = benchvision::reference_camera(2040, 1086);
  benchvision::Hog hog(input_height);
  const double dists[] = {8, 12, 16, 24};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<eval::NoiseSample> samples;
  mcdt::cli::ProgressLine progress(isatty(fileno(stderr)) != 0);  // on a terminal only
  for (int i = 0; i < frames; ++i) {
    const double d = dists[i % 4];
    auto shot = benchvision::render_shot(renderers, K, d, i / 4, (frames + 3) / 4, i % 4);
    if (!shot) continue;
    const Box& t = shot->truth;
    const double rel = rel_min + (rel_max - rel_min) * U(rng);
    double h = std::min(t.height() / rel, double(K.height)), w = std::min(h * 4.0 / 3.0, double(K.width));
    const double cu = 0.5 * (t.left + t.right) + 0.6 * (U(rng) - 0.5) * std::max(0.0, w - t.width());
    const double cv = 0.5 * (t.top + t.bottom) + 0.6 * (U(rng) - 0.5) * std::max(0.0, h - t.height());
    const double x = std::clamp(cu - w / 2, 0.0, K.width - w), y = std::clamp(cv - h / 2, 0.0, K.height - h);
    eval::NoiseSample s;
    s.truth = t;
    s.roi = RegionOfInterest{x, y, w, h, RegionOfInterest::Origin::kTrack};
    auto res = run_detector(hog, shot->frame.image, "bgr8", {s.roi});
    if (!res) {
      std::fprintf(stderr, "detector failed: %s\n", res.status().to_string().c_str());
      return 1;
    }
    s.detections = res->detections.boxes;
    samples.push_back(std::move(s));
    progress.update(i + 1, frames, "frames");
  }
  progress.finish();
  auto model = eval::characterize_detector(samples);
  if (!model) {
    std::fprintf(stderr, "%s\n", model.status().to_string().c_str());
    return 1;
  }
  std::printf("## hog_people (input height %d) on rendered frames, relative height %.2f-%.2f\n\n", input_height,
              rel_min, rel_max);
  std::printf("%s\n", eval::to_markdown(*model).c_str());
  // Per relative-height bin: ROI-relative noise is constant across bins; person-relative
  // noise grows as the relative height squared.
  std::printf("| relative height | matched | var top | var bottom | var left | var right | (of ROI side^2) |\n"
              "|---|---|---|---|---|---|---|\n");
  double bins[5];
  for (int b = 0; b < 5; ++b) bins[b] = rel_min + (rel_max - rel_min) * b / 4.0;
  bins[4] += 1e-9;
  for (int b = 0; b + 1 < 5; ++b) {
    std::vector<eval::NoiseSample> sub;
    for (const auto& s : samples) {
      const double rel = s.truth.height() / s.roi.height;
      if (rel >= bins[b] && rel < bins[b + 1]) sub.push_back(s);
    }
    auto m = eval::characterize_detector(sub);
    if (!m || m->matched == 0) continue;
    std::printf("| %.2f - %.2f | %zu | %.5f | %.5f | %.5f | %.5f | |\n", bins[b], bins[b + 1], m->matched,
                m->top.variance, m->bottom.variance, m->left.variance, m->right.variance);
  }
  std::printf("\n```yaml\n%s%s%s```\n", eval::to_box_to_world_yaml(*model).c_str(),
              eval::to_box_to_world_yaml(*model, eval::NoiseFit::kRobust).c_str(),
              eval::to_box_to_world_yaml(*model, eval::NoiseFit::kRoiPlusBox).c_str());
  return 0;
}
