// The simulated detector's statistics match its parameters (paper Table I and Sec. III-D).

#include <cmath>

#include <gtest/gtest.h>

#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/roi.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "sim_ssd_node.hpp"

namespace {

using mcdt::testing::NodeRunner;

mcdt::SimulatedView view_with_box(double top, double bottom, double left, double right) {
  mcdt::SimulatedView v;
  v.image_width = 2040;
  v.image_height = 1086;
  v.person_in_front = true;
  v.person_box = {top, bottom, left, right};
  return v;
}

NodeRunner open_detector(std::map<std::string, mcdt::ParamValue> params, std::uint64_t seed = 3) {
  auto r = NodeRunner::create<mcdt::sim::SimSsdNode>();
  mcdt::NodeContext ctx;
  ctx.seed = seed;
  EXPECT_TRUE(r.open(params, ctx).ok());
  return r;
}

TEST(SimSsd, EdgeNoiseVariancesMatchTheRoiRelativeModel) {
  auto r = open_detector({{"false_positive_rate", 0.0}, {"max_detection_chance", 1.0}});
  // A 533x400 ROI (4:3) around a 200x240 px box: relative height 0.5, each edge at least
  // 4 sigma from the ROI border (no clamping) and the width 4.8 sigma from inverting.
  const double roi_w = 1600.0 / 3.0;
  const mcdt::RegionOfInterest roi{1000 - roi_w / 2, 250, roi_w, 400, mcdt::RegionOfInterest::Origin::kTrack};
  const auto view = view_with_box(350, 550, 880, 1120);
  r.set_input("roi", roi);
  const int n = 20000;
  double s[4] = {0, 0, 0, 0}, q[4] = {0, 0, 0, 0};
  int detected = 0;
  for (int i = 0; i < n; ++i) {
    r.set_input("view", view, mcdt::Stamp{i, std::uint64_t(i), 1});
    ASSERT_TRUE(r.process().ok());
    const auto* d = r.last<mcdt::Detections>("detections");
    ASSERT_NE(d, nullptr);
    if (d->boxes.empty()) continue;
    ++detected;
    const auto& b = d->boxes[0];
    const double e[4] = {(b.top - 350) / 400.0, (b.bottom - 550) / 400.0, (b.left - 880) / roi_w,
                         (b.right - 1120) / roi_w};
    for (int k = 0; k < 4; ++k) s[k] += e[k], q[k] += e[k] * e[k];
  }
  EXPECT_EQ(detected, n);  // at chance 1 the noise never loses a detection
  const double expected[4] = {0.0014, 0.0045, 0.0039, 0.0035};
  for (int k = 0; k < 4; ++k) {
    const double mean = s[k] / n, var = q[k] / n - mean * mean;
    // Sample variance: relative standard error sqrt(2/n) = 1 %; allow 5 %.
    EXPECT_NEAR(var / expected[k], 1.0, 0.05) << "edge " << k;
    EXPECT_NEAR(mean, 0.0, 4 * std::sqrt(expected[k] / n)) << "edge " << k;
  }
}

TEST(SimSsd, DetectionChanceFollowsRelativeHeight) {
  // Edge noise made negligible: only the chance function is measured.
  auto r = open_detector({{"false_positive_rate", 0.0}, {"rel_var_top", 1e-8}, {"rel_var_bottom", 1e-8},
                          {"rel_var_left", 1e-8}, {"rel_var_right", 1e-8}});
  const double roi_h = 600;
  const mcdt::RegionOfInterest roi{600, 200, 800, roi_h, mcdt::RegionOfInterest::Origin::kTrack};
  r.set_input("roi", roi);
  for (double rel : {0.05, 0.10, 0.15, 0.20, 0.25, 0.40, 0.80}) {
    const double h = rel * roi_h, top = 500 - h / 2;
    const auto view = view_with_box(top, top + h, 1000 - 0.2 * h, 1000 + 0.2 * h);
    const int n = 4000;
    int hits = 0;
    for (int i = 0; i < n; ++i) {
      r.set_input("view", view, mcdt::Stamp{i, std::uint64_t(i), 1});
      ASSERT_TRUE(r.process().ok());
      hits += !r.last<mcdt::Detections>("detections")->boxes.empty();
    }
    const double p = r.node<mcdt::sim::SimSsdNode>().detection_chance(rel);
    const double expected_p = rel <= 0.10 ? 0.0 : rel >= 0.30 ? 0.95 : 0.95 * (rel - 0.10) / 0.20;
    EXPECT_NEAR(p, expected_p, 1e-12);
    const double sigma = std::sqrt(std::max(p * (1 - p), 1e-6) / n);
    EXPECT_NEAR(double(hits) / n, p, 4 * sigma + 1e-9) << "relative height " << rel;
  }
}

TEST(SimSsd, PersonCutByTheRoiGivesATruncatedBox) {
  auto r = open_detector({{"false_positive_rate", 0.0}, {"max_detection_chance", 1.0}});
  // The ROI ends at v = 500 while the person reaches v = 560: the bottom edge touches it.
  const mcdt::RegionOfInterest roi{800, 200, 400, 300, mcdt::RegionOfInterest::Origin::kTrack};
  r.set_input("roi", roi);
  int at_border = 0, detected = 0;
  for (int i = 0; i < 500; ++i) {
    r.set_input("view", view_with_box(360, 560, 960, 1040), mcdt::Stamp{i, std::uint64_t(i), 1});
    ASSERT_TRUE(r.process().ok());
    const auto* d = r.last<mcdt::Detections>("detections");
    if (d->boxes.empty()) continue;
    ++detected;
    EXPECT_LE(d->boxes[0].bottom, 500.0);
    at_border += d->boxes[0].bottom == 500.0;
  }
  EXPECT_GT(detected, 0);
  // Noise on the cut edge is clamped to the ROI: about half the boxes sit on the border.
  EXPECT_GT(at_border, detected / 3);
}

TEST(SimSsd, NoRoiMeansTheWholeImageAndPersonOutsideTheRoiIsMissed) {
  auto r = open_detector({{"false_positive_rate", 0.0}, {"max_detection_chance", 1.0}, {"rel_var_left", 1e-8},
                          {"rel_var_right", 1e-8}, {"rel_var_top", 1e-8}, {"rel_var_bottom", 1e-8}});
  r.set_input("view", view_with_box(400, 800, 960, 1080));
  ASSERT_TRUE(r.process().ok());
  const auto* d = r.last<mcdt::Detections>("detections");
  ASSERT_NE(d, nullptr) << r.last_did_not_run_reason();
  EXPECT_EQ(d->roi.width, 2040);
  EXPECT_EQ(d->roi.height, 1086);
  EXPECT_EQ(d->boxes.size(), 1u);  // 400/1086 = 37 % of the image: always detected at chance 1
  r.set_input("roi", mcdt::RegionOfInterest{0, 0, 400, 300, mcdt::RegionOfInterest::Origin::kTrack});
  r.set_input("view", view_with_box(400, 800, 960, 1080));  // the trigger port was consumed
  ASSERT_TRUE(r.process().ok());
  ASSERT_NE(r.last<mcdt::Detections>("detections"), nullptr);
  EXPECT_TRUE(r.last<mcdt::Detections>("detections")->boxes.empty());
}

TEST(SimSsd, FalsePositiveRateIsPoissonPerFrame) {
  auto r = open_detector({{"false_positive_rate", 0.5}});
  mcdt::SimulatedView empty;
  empty.image_width = 2040;
  empty.image_height = 1086;
  empty.person_in_front = false;
  const int n = 10000;
  std::size_t boxes = 0;
  for (int i = 0; i < n; ++i) {
    r.set_input("view", empty, mcdt::Stamp{i, std::uint64_t(i), 1});
    ASSERT_TRUE(r.process().ok());
    boxes += r.last<mcdt::Detections>("detections")->boxes.size();
  }
  EXPECT_NEAR(double(boxes) / n, 0.5, 4 * std::sqrt(0.5 / n));
}

TEST(SimSsd, RejectsAnInvertedChanceRamp) {
  auto r = NodeRunner::create<mcdt::sim::SimSsdNode>();
  auto st = r.open({{"zero_chance_below", 0.4}, {"full_chance_above", 0.3}});
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("full_chance_above"), std::string::npos);
}

}  // namespace

TEST(SimSsd, EdgeNoiseNeverTurnsADetectionIntoAMiss) {
  // Whole 2040 px wide frame, a 60 px wide person: left/right noise sd 127/121 px, so the
  // edges cross on about 4 draws in 10. The chance model alone decides occurrence (at
  // chance 1 every frame has the person's box); crossed edges are put back in order, which
  // keeps the centre's noise the model's: var(centre) = (var_l + var_r) / 4.
  // Seeds 1-16; per seed both checks at 4.5 sigma (two-sided 7e-6 each).
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    auto r = open_detector({{"false_positive_rate", 0.0}, {"max_detection_chance", 1.0}}, seed);
    const int n = 4000;
    int detected = 0;
    double s = 0, q = 0;
    for (int i = 0; i < n; ++i) {
      r.set_input("view", view_with_box(300, 800, 990, 1050), mcdt::Stamp{i, std::uint64_t(i), 1});
      ASSERT_TRUE(r.process().ok());
      for (const auto& b : r.last<mcdt::Detections>("detections")->boxes) {
        EXPECT_GE(b.right - b.left, 1.0);
        EXPECT_GE(b.bottom - b.top, 1.0);
        const double e = (0.5 * (b.left + b.right) - 1020.0) / 2040.0;
        s += e, q += e * e;
        ++detected;
      }
    }
    EXPECT_EQ(detected, n) << "seed " << seed;
    const double expected = (0.0039 + 0.0035) / 4, mean = s / n, var = q / n - mean * mean;
    // Sample variance: relative standard error sqrt(2/n) = 2.2 %; 4.5 sigma = 10 %.
    EXPECT_NEAR(var / expected, 1.0, 0.10) << "seed " << seed;
    EXPECT_NEAR(mean, 0.0, 4.5 * std::sqrt(expected / n)) << "seed " << seed;
  }
}

TEST(SimSsd, NoisyBoxOrdersCrossedEdgesAndStaysInsideTheRoi) {
  const mcdt::RegionOfInterest roi{100, 50, 400, 300, mcdt::RegionOfInterest::Origin::kTrack};
  const mcdt::Box visible{200, 100, 240, 260};
  const double sd[4] = {1, 1, 1, 1};
  // Left pushed 60 px right, right 60 px left: crossed, so put back in order.
  const double crossed[4] = {0, 0, 60, -60};
  auto b = mcdt::sim::noisy_box(visible, crossed, sd, roi);
  EXPECT_DOUBLE_EQ(b.left, 180);
  EXPECT_DOUBLE_EQ(b.right, 260);
  EXPECT_DOUBLE_EQ(b.top, 100);
  EXPECT_DOUBLE_EQ(b.bottom, 260);
  // Both edges pushed past the ROI's right border: a one-pixel box inside the ROI.
  const double outside[4] = {0, 0, 1000, 1000};
  b = mcdt::sim::noisy_box(visible, outside, sd, roi);
  EXPECT_DOUBLE_EQ(b.right, 500);
  EXPECT_DOUBLE_EQ(b.left, 499);
}
