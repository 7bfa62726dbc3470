// The detector-noise characterisation (eval/detector_noise.hpp) recovers the model of the
// simulated detector it is run on: sim_ssd's Table I edge variances, its detection chance
// per relative height and its false-positive rate.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <mcdt/eval/detector_noise.hpp>
#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "sim_ssd_node.hpp"

namespace {

using mcdt::Box;
using mcdt::RegionOfInterest;
using mcdt::testing::NodeRunner;
using mcdt::eval::NoiseSample;

/// Runs sim_ssd on `n` frames: a person box of relative height in [rel_lo, rel_hi] inside a
/// 4:3 ROI of random size and place (the box kept off the ROI border unless `near_border`).
std::vector<NoiseSample> run_sim_ssd(NodeRunner& r, int n, double rel_lo, double rel_hi, std::uint64_t seed,
                                     double aspect = 0.4, bool near_border = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<NoiseSample> out;
  for (int i = 0; i < n; ++i) {
    const double roi_h = 200 + 700 * U(rng), roi_w = roi_h * 4 / 3;
    const RegionOfInterest roi{100 + 300 * U(rng), 50 + 100 * U(rng), roi_w, roi_h, RegionOfInterest::Origin::kTrack};
    const double h = roi_h * (rel_lo + (rel_hi - rel_lo) * U(rng)), w = aspect * h;
    // Centre within the middle of the ROI (or anywhere, edges may leave it).
    const double spread = near_border ? 1.0 : 0.2;
    const double cu = roi.x + roi_w * (0.5 + spread * (U(rng) - 0.5));
    const double cv = roi.y + roi_h * (0.5 + spread * (U(rng) - 0.5));
    mcdt::SimulatedView v;
    v.image_width = 2040;
    v.image_height = 1086;
    v.person_in_front = true;
    v.person_box = {cv - h / 2, cv + h / 2, cu - w / 2, cu + w / 2};
    r.set_input("roi", roi);
    r.set_input("view", v, mcdt::Stamp{i, std::uint64_t(i), 1});
    EXPECT_TRUE(r.process().ok());
    const auto* d = r.last<mcdt::Detections>("detections");
    if (!d) continue;
    NoiseSample s;
    s.truth = Box{cu - w / 2, cv - h / 2, cu + w / 2, cv + h / 2, 1.f, 15};
    s.roi = roi;
    s.detections = d->boxes;
    out.push_back(std::move(s));
  }
  return out;
}

NodeRunner open_sim_ssd(std::map<std::string, mcdt::ParamValue> p) {
  auto r = NodeRunner::create<mcdt::sim::SimSsdNode>();
  mcdt::NodeContext ctx;
  ctx.seed = 5;
  EXPECT_TRUE(r.open(p, ctx).ok());
  return r;
}

TEST(DetectorNoise, RecoversSimSsdTableOneVariancesAndFalsePositiveRate) {
  // Relative height 0.4-0.6 in the middle of the ROI: every edge >= 3 sigma from the
  // border, so sim_ssd's truncation does not bend the distribution; boxes as wide as tall,
  // so the edge noise (a 0.06 ROI-width sd on left and right) never makes the IoU match
  // reject a box (with a person's 0.4 aspect it does, and the measured variance of left
  // and right comes out ~30 % low: characterise on large, wide boxes or lower match_iou).
  NodeRunner r = open_sim_ssd({{"max_detection_chance", 1.0}});
  const auto samples = run_sim_ssd(r, 20000, 0.4, 0.6, 1, 1.0);
  auto m = mcdt::eval::characterize_detector(samples);
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  std::printf("%s%s", mcdt::eval::to_markdown(*m).c_str(), mcdt::eval::to_box_to_world_yaml(*m).c_str());
  const std::pair<const mcdt::eval::EdgeNoise*, double> edges[] = {
      {&m->top, 0.0014}, {&m->bottom, 0.0045}, {&m->left, 0.0039}, {&m->right, 0.0035}};
  for (const auto& [e, var] : edges) {
    ASSERT_GT(e->count, 15000u);
    // Sample variance: relative standard error sqrt(2/n) ~ 1 %; allow 5 %.
    EXPECT_NEAR(e->variance / var, 1.0, 0.05);
    EXPECT_NEAR(e->robust_variance / var, 1.0, 0.08);  // MAD: ~2.3 % standard error
    EXPECT_NEAR(e->mean, 0.0, 4 * std::sqrt(var / double(e->count)));
  }
  // sim_ssd's noise is ROI-relative: the two-term fit puts (nearly) all of it there. Only
  // checked on top and bottom: with relative heights 0.4-0.6 only, the split is weakly
  // identified (the two regressors are nearly proportional; the 0.2-0.9 spread of the next
  // test separates them), and left/right see box widths of 0.3-0.45 ROI widths.
  for (const auto& [e, var] : {edges[0], edges[1]}) {
    EXPECT_NEAR(e->roi_part / var, 1.0, 0.15);
    EXPECT_LT(e->box_part * 0.16, 0.15 * var);  // (box / ROI side)^2 >= 0.16 here
  }
  // Poisson false positives at 0.02 per frame (the default), plus the person's own boxes
  // that the noise pushed below the IoU match (at most the unmatched frames): 4 sd.
  const double fp = m->false_positives_per_frame(), sd = 4 * std::sqrt(0.02 / 20000.0);
  const double unmatched = 1.0 - double(m->matched) / double(m->frames);
  EXPECT_GT(fp, 0.02 - sd);
  EXPECT_LT(fp, 0.02 + unmatched + sd);
  // The YAML carries the variances in box_to_world's parameter names.
  const std::string yaml = mcdt::eval::to_box_to_world_yaml(*m);
  EXPECT_NE(yaml.find("edge_rel_var_bottom: 0.004"), std::string::npos) << yaml;
}

TEST(DetectorNoise, RecoversTheDetectionChancePerRelativeHeight) {
  // Edge noise negligible (a small box under the paper's noise is often inverted, a miss
  // the chance function does not describe); no false positives.
  NodeRunner r = open_sim_ssd({{"false_positive_rate", 0.0}, {"rel_var_top", 1e-8}, {"rel_var_bottom", 1e-8},
                               {"rel_var_left", 1e-8}, {"rel_var_right", 1e-8}});
  const auto samples = run_sim_ssd(r, 40000, 0.0, 1.0, 2);
  auto m = mcdt::eval::characterize_detector(samples);
  ASSERT_TRUE(m.ok());
  const auto& node = r.node<mcdt::sim::SimSsdNode>();
  for (const auto& b : m->chance) {
    ASSERT_GT(b.trials, 1000u);
    // Relative heights are uniform within a bin and the chance is piecewise linear: its
    // mean over the bin is the average of the two ends plus the kinks' effect; sample it.
    double expect = 0;
    for (int k = 0; k < 100; ++k) expect += node.detection_chance(b.lo + (b.hi - b.lo) * (k + 0.5) / 100) / 100;
    const double sd = std::sqrt(std::max(expect * (1 - expect), 1e-4) / double(b.trials));
    EXPECT_NEAR(b.chance(), expect, 4 * sd + 1e-3) << "bin " << b.lo << " - " << b.hi;
  }
  EXPECT_EQ(m->false_positives, 0u);
}

// A person-relative detector: each edge's error is N(0, a R^2 + b B^2) with R the ROI side
// and B the true box side, over relative heights 0.2-0.9. The two-term fit recovers a, b.
TEST(DetectorNoise, TwoTermFitSeparatesRoiAndPersonRelativeNoise) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> n(0, 1);
  const double a = 0.0002, b = 0.0016;  // b: 4 % of the box height, sd
  std::vector<NoiseSample> samples;
  for (int i = 0; i < 40000; ++i) {
    const double roi_h = 300 + 500 * U(rng), roi_w = roi_h * 4 / 3;
    const RegionOfInterest roi{100, 50, roi_w, roi_h, RegionOfInterest::Origin::kTrack};
    const double h = roi_h * (0.2 + 0.7 * U(rng)), w = 0.6 * roi_w * (0.2 + 0.7 * U(rng));
    const double cu = roi.x + roi_w / 2, cv = roi.y + roi_h / 2;
    NoiseSample s;
    s.roi = roi;
    s.truth = Box{cu - w / 2, cv - h / 2, cu + w / 2, cv + h / 2, 1.f, 15};
    auto e = [&](double R, double B) { return std::sqrt(a * R * R + b * B * B) * n(rng); };
    s.detections = {Box{s.truth.left + e(roi_w, w), s.truth.top + e(roi_h, h), s.truth.right + e(roi_w, w),
                        s.truth.bottom + e(roi_h, h), 0.9f, 15}};
    samples.push_back(std::move(s));
  }
  auto m = mcdt::eval::characterize_detector(samples);
  ASSERT_TRUE(m.ok());
  for (const mcdt::eval::EdgeNoise* e : {&m->top, &m->bottom, &m->left, &m->right}) {
    EXPECT_NEAR(e->roi_part, a, 0.15 * a);
    EXPECT_NEAR(e->box_part, b, 0.1 * b);
  }
  const std::string yaml = mcdt::eval::to_box_to_world_yaml(*m, mcdt::eval::NoiseFit::kRoiPlusBox);
  EXPECT_NE(yaml.find("edge_box_rel_var_top: 0.001"), std::string::npos) << yaml;
}

TEST(DetectorNoise, TruncatedEdgesAreNotCountedAndBadInputIsNamed) {
  // The true top lies above the ROI: only bottom, left and right are counted.
  NoiseSample s;
  s.roi = RegionOfInterest{0, 100, 400, 300, RegionOfInterest::Origin::kTrack};
  s.truth = Box{150, 50, 250, 300, 1.f, 15};
  s.detections = {Box{152, 100, 251, 305, 0.9f, 15}, Box{0, 300, 20, 340, 0.5f, 15}};
  auto m = mcdt::eval::characterize_detector({s});
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->top.count, 0u);
  EXPECT_EQ(m->bottom.count, 1u);
  EXPECT_NEAR(m->bottom.mean, 5.0 / 300.0, 1e-12);
  EXPECT_NEAR(m->left.mean, 2.0 / 400.0, 1e-12);
  EXPECT_EQ(m->false_positives, 1u);  // the second box
  // Bad input names the sample and the reason.
  NoiseSample bad = s;
  bad.roi.width = 0;
  auto e = mcdt::eval::characterize_detector({s, bad});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("sample 1"), std::string::npos);
  bad = s;
  bad.truth.bottom = std::nan("");
  EXPECT_FALSE(mcdt::eval::characterize_detector({bad}).ok());
  mcdt::eval::CharacterizationOptions o;
  o.relative_height_bins = {0.0, 0.5, 0.5};
  EXPECT_FALSE(mcdt::eval::characterize_detector({s}, o).ok());
  o = {};
  o.match_iou = 0;
  EXPECT_FALSE(mcdt::eval::characterize_detector({s}, o).ok());
}

}  // namespace
