// decode_nanodet on hand-made head outputs: distribution integrals, cell centres per
// stride, class filter and threshold, clipping, output matching and its errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "nanodet_decoder.hpp"

namespace mcdt::vision {
namespace {

constexpr int kInput = 64, kClasses = 3, kRegMax = 10, kBins = kRegMax + 1;

/// Outputs of a 64x64 NanoDet head (strides 8, 16, 32 -> 64, 16, 4 cells): scores zero,
/// distribution logits zero (uniform: every side at mean 5 bins).
struct Head {
  std::vector<cv::Mat> outs;  // cls8, reg8, cls16, reg16, cls32, reg32
  Head() {
    for (int s : {8, 16, 32}) {
      const int n = (kInput / s) * (kInput / s);
      int cls[] = {1, n, kClasses}, reg[] = {1, n, 4 * kBins};
      outs.emplace_back(3, cls, CV_32F, cv::Scalar(0));
      outs.emplace_back(3, reg, CV_32F, cv::Scalar(0));
    }
  }
  static int level(int stride) { return stride == 8 ? 0 : stride == 16 ? 1 : 2; }
  float& score(int stride, int cell, int c) { return outs[2 * level(stride)].ptr<float>(0, cell)[c]; }
  float* side(int stride, int cell, int k) { return outs[2 * level(stride) + 1].ptr<float>(0, cell) + k * kBins; }
  /// All of side k's mass on one bin.
  void peak(int stride, int cell, int k, int bin) { side(stride, cell, k)[bin] = 60.f; }
};

DecodeOptions options(std::vector<int> classes = {}) {
  DecodeOptions o;
  o.input_width = o.input_height = kInput;
  o.score_threshold = 0.3f;
  o.class_ids = std::move(classes);
  o.nanodet_reg_max = kRegMax;
  return o;
}

TEST(NanoDetDecoder, OneConfidentCellGivesItsDistanceBox) {
  Head h;
  const int cell = 2 * 8 + 5;  // stride 8: row 2, col 5 -> centre (44, 20)
  h.score(8, cell, 0) = 0.9f;
  h.peak(8, cell, 0, 2);  // left 2 bins = 16 px
  h.peak(8, cell, 1, 1);  // top 8 px
  h.peak(8, cell, 2, 1);  // right 8 px
  h.peak(8, cell, 3, 4);  // bottom 32 px
  auto boxes = decode_nanodet(h.outs, options());
  ASSERT_TRUE(boxes.ok()) << boxes.status().to_string();
  ASSERT_EQ(boxes->size(), 1u);
  const Box& b = boxes->front();
  EXPECT_NEAR(b.left, 44 - 16, 1e-6);
  EXPECT_NEAR(b.top, 20 - 8, 1e-6);
  EXPECT_NEAR(b.right, 44 + 8, 1e-6);
  EXPECT_NEAR(b.bottom, 20 + 32, 1e-6);
  EXPECT_FLOAT_EQ(b.score, 0.9f);
  EXPECT_EQ(b.class_id, 0);
}

TEST(NanoDetDecoder, DistanceIsTheSoftmaxMeanTimesTheStride) {
  Head h;
  const int cell = 1 * 4 + 2;  // stride 16: row 1, col 2 -> centre (40, 24)
  h.score(16, cell, 2) = 0.5f;
  for (int k = 0; k < 3; ++k) h.side(16, cell, k)[0] = h.side(16, cell, k)[2] = 30.f;  // two equal peaks
  h.side(16, cell, 3)[1] = 5.f;  // bottom: a soft distribution, logit 5 at bin 1, 0 elsewhere
  auto boxes = decode_nanodet(h.outs, options());
  ASSERT_TRUE(boxes.ok());
  ASSERT_EQ(boxes->size(), 1u);
  const Box& b = boxes->front();
  // Sides 0..2: mean = (2 e^30 + (55 - 0 - 2)) / (2 e^30 + 9) bins (55 = 0 + 1 + ... + 10).
  const double e30 = std::exp(30.0), two_peaks = (2 * e30 + 53) / (2 * e30 + 9);
  EXPECT_NEAR(b.left, 40 - 16 * two_peaks, 1e-9);
  EXPECT_NEAR(b.top, 24 - 16 * two_peaks, 1e-9);
  EXPECT_NEAR(b.right, 40 + 16 * two_peaks, 1e-9);
  const double e5 = std::exp(5.0), soft = (1 * e5 + (55 - 1)) / (e5 + 10);  // 1.28 bins
  EXPECT_NEAR(b.bottom, 24 + 16 * soft, 1e-9);
  EXPECT_FLOAT_EQ(b.score, 0.5f);
  EXPECT_EQ(b.class_id, 2);
}

TEST(NanoDetDecoder, BoxesAreClippedToTheInput) {
  Head h;
  h.score(32, 0, 0) = 0.8f;                 // stride 32, cell 0: centre (16, 16)
  for (int k = 0; k < 4; ++k) h.peak(32, 0, k, 10);  // 320 px each side
  auto boxes = decode_nanodet(h.outs, options());
  ASSERT_TRUE(boxes.ok());
  ASSERT_EQ(boxes->size(), 1u);
  EXPECT_EQ(boxes->front().left, 0);
  EXPECT_EQ(boxes->front().top, 0);
  EXPECT_EQ(boxes->front().right, kInput);
  EXPECT_EQ(boxes->front().bottom, kInput);
}

TEST(NanoDetDecoder, CentreOffsetShiftsTheCells) {
  Head h;
  const int cell = 4 * 8 + 4;  // stride 8: row 4, col 4
  h.score(8, cell, 1) = 0.7f;
  for (int k = 0; k < 4; ++k) h.peak(8, cell, k, 1);  // 8 px each side
  auto legacy = decode_nanodet(h.outs, options());   // offset 0.5: centre (36, 36)
  DecodeOptions plus = options();
  plus.nanodet_center_offset = 0.0;                   // NanoDet-Plus: centre (32, 32)
  auto shifted = decode_nanodet(h.outs, plus);
  ASSERT_TRUE(legacy.ok() && shifted.ok());
  ASSERT_EQ(legacy->size(), 1u);
  ASSERT_EQ(shifted->size(), 1u);
  EXPECT_NEAR(legacy->front().left, 28, 1e-9);
  EXPECT_NEAR(legacy->front().bottom, 44, 1e-9);
  EXPECT_NEAR(shifted->front().left, 24, 1e-9);
  EXPECT_NEAR(shifted->front().bottom, 40, 1e-9);
}

TEST(NanoDetDecoder, ClassFilterAndThreshold) {
  Head h;
  h.score(8, 10, 0) = 0.9f;   // person
  h.score(8, 10, 2) = 0.95f;  // another class at the same cell: its own candidate
  h.score(16, 3, 0) = 0.29f;  // below the threshold
  h.score(32, 1, 0) = 0.31f;  // just above
  auto all = decode_nanodet(h.outs, options());
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->size(), 3u);
  auto persons = decode_nanodet(h.outs, options({0}));
  ASSERT_TRUE(persons.ok());
  ASSERT_EQ(persons->size(), 2u);
  for (const Box& b : *persons) EXPECT_EQ(b.class_id, 0);
  EXPECT_FLOAT_EQ(std::max((*persons)[0].score, (*persons)[1].score), 0.9f);
}

TEST(NanoDetDecoder, OutputOrderDoesNotMatter) {
  Head h;
  h.score(16, 5, 0) = 0.6f;
  h.peak(16, 5, 0, 3);
  auto ref = decode_nanodet(h.outs, options());
  std::vector<cv::Mat> shuffled = h.outs;
  std::mt19937 rng(7);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  auto got = decode_nanodet(shuffled, options());
  ASSERT_TRUE(ref.ok() && got.ok());
  ASSERT_EQ(ref->size(), 1u);
  ASSERT_EQ(got->size(), 1u);
  EXPECT_EQ(ref->front().left, got->front().left);
  auto levels = match_nanodet_outputs(shuffled, options());
  ASSERT_TRUE(levels.ok());
  ASSERT_EQ(levels->size(), 3u);
  EXPECT_EQ((*levels)[0].stride, 8);
  EXPECT_EQ((*levels)[2].stride, 32);
  EXPECT_EQ((*levels)[2].grid_width, 2);
}

TEST(NanoDetDecoder, NonSquareInputUsesCeilGrids) {
  // 80 x 48 input, one level: stride 32 grid is ceil(80/32) x ceil(48/32) = 3 x 2 cells.
  DecodeOptions o = options();
  o.input_width = 80;
  o.input_height = 48;
  int cls[] = {1, 6, kClasses}, reg[] = {1, 6, 4 * kBins};
  std::vector<cv::Mat> outs = {cv::Mat(3, cls, CV_32F, cv::Scalar(0)), cv::Mat(3, reg, CV_32F, cv::Scalar(0))};
  const int cell = 5;  // row 1, col 2 of a 3-wide grid -> centre (80, 48)
  outs[0].ptr<float>(0, cell)[0] = 0.9f;
  float* d = outs[1].ptr<float>(0, cell);
  d[0 * kBins + 1] = 60.f;  // left 32 px
  d[1 * kBins + 1] = 60.f;  // top 32 px
  d[2 * kBins + 0] = 60.f;  // right 0
  d[3 * kBins + 0] = 60.f;  // bottom 0
  auto boxes = decode_nanodet(outs, o);
  ASSERT_TRUE(boxes.ok()) << boxes.status().to_string();
  ASSERT_EQ(boxes->size(), 1u);
  EXPECT_NEAR(boxes->front().left, 48, 1e-9);
  EXPECT_NEAR(boxes->front().top, 16, 1e-9);
  EXPECT_NEAR(boxes->front().right, 80, 1e-9);
  EXPECT_NEAR(boxes->front().bottom, 48, 1e-9);
}

TEST(NanoDetDecoder, MismatchedOutputsAreRefusedWithTheShapes) {
  Head h;
  std::vector<cv::Mat> missing(h.outs.begin(), h.outs.end() - 1);  // reg32 dropped
  auto st = match_nanodet_outputs(missing, options());
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.status().message().find("stride 32 lacks its box distributions"), std::string::npos)
      << st.status().message();
  DecodeOptions plus = options();
  plus.nanodet_reg_max = 7;  // 44 channels are then scores: every level has two score outputs
  st = match_nanodet_outputs(h.outs, plus);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.status().message().find("[1, N, 32]"), std::string::npos) << st.status().message();
  int odd[] = {1, 50, kClasses};
  st = match_nanodet_outputs({cv::Mat(3, odd, CV_32F, cv::Scalar(0))}, options());
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.status().message().find("N = 50 matches no stride"), std::string::npos) << st.status().message();
  int flat[] = {64, 3};
  EXPECT_FALSE(match_nanodet_outputs({cv::Mat(2, flat, CV_32F, cv::Scalar(0))}, options()).ok());
  EXPECT_FALSE(match_nanodet_outputs({}, options()).ok());
}

}  // namespace
}  // namespace mcdt::vision
