// Out-of-sequence measurements: random 0-300 ms delays and reordering give the in-order
// result; too-old measurements are dropped and counted; bad input rejected.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "mcdt/estimation/oos_filter.hpp"

namespace mcdt::estimation {
namespace {

std::vector<PositionMeasurement> two_sensor_stream(std::mt19937_64& rng, double duration) {
  std::normal_distribution<double> n01;
  std::vector<PositionMeasurement> ms;
  for (int s = 0; s < 2; ++s) {
    for (double t = 0.05 + 0.13 * s; t <= duration; t += 0.25) {
      PositionMeasurement m;
      m.time = t;
      m.source = s;
      m.z = Eigen::Vector3d(0.5 * t + 0.3 * n01(rng), 0.2 * t + 0.3 * n01(rng), 0.85 + 0.1 * n01(rng));
      Eigen::Matrix3d A = Eigen::Matrix3d::Random() * 0.3;
      m.R = A * A.transpose() + 0.05 * Eigen::Matrix3d::Identity();
      ms.push_back(m);
    }
  }
  std::stable_sort(ms.begin(), ms.end(),
                   [](const PositionMeasurement& a, const PositionMeasurement& b) { return a.time < b.time; });
  return ms;
}

void expect_same(const PersonState& a, const PersonState& b, double tol) {
  EXPECT_LE((a.mean - b.mean).cwiseAbs().maxCoeff(), tol + 0.0) << "";
  EXPECT_LE((a.covariance - b.covariance).cwiseAbs().maxCoeff(), tol + 0.0) << "";
  EXPECT_DOUBLE_EQ(a.time, b.time);
}

TEST(OutOfSequence, DelayedAndReorderedEqualsInOrder) {
  const ExponentialDecelerationModel model;
  for (bool gated : {false, true}) {
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      std::mt19937_64 rng(seed);
      const auto ms = two_sensor_stream(rng, 20.0);
      OosFilterOptions opt;
      opt.capacity = 30;
      if (gated) opt.gate_probability = 0.99;
      OutOfSequenceFilter in_order(model, model.initial_state(ms.front().z, 0.0), opt);
      for (const auto& m : ms) ASSERT_TRUE(in_order.insert(m).ok());
      // Arrival = capture + U(0, 300 ms) delay.
      std::uniform_real_distribution<double> delay(0.0, 0.3);
      std::vector<std::pair<double, PositionMeasurement>> arrivals;
      for (const auto& m : ms) arrivals.push_back({m.time + delay(rng), m});
      std::sort(arrivals.begin(), arrivals.end(), [](auto& a, auto& b) { return a.first < b.first; });
      OutOfSequenceFilter late(model, model.initial_state(ms.front().z, 0.0), opt);
      for (const auto& a : arrivals) ASSERT_TRUE(late.insert(a.second).ok());
      EXPECT_GT(late.reordered(), 0u);
      EXPECT_EQ(late.dropped_too_old(), 0u);
      expect_same(in_order.latest(), late.latest(), 1e-9);
      EXPECT_EQ(in_order.gated_out(), late.gated_out());
      auto pa = in_order.predicted(25.0), pb = late.predicted(25.0);
      ASSERT_TRUE(pa.ok() && pb.ok());
      expect_same(*pa, *pb, 1e-9);
    }
  }
}

TEST(OutOfSequence, OlderThanTheCacheIsDroppedAndCounted) {
  const ExponentialDecelerationModel model;
  std::mt19937_64 rng(3);
  const auto ms = two_sensor_stream(rng, 10.0);
  OosFilterOptions opt;
  opt.capacity = 5;
  OutOfSequenceFilter f(model, model.initial_state(ms.front().z, 0.0), opt);
  for (size_t i = 10; i < ms.size(); ++i) ASSERT_TRUE(f.insert(ms[i]).ok());
  EXPECT_EQ(f.size(), 5u);
  const PersonState before = f.latest();
  auto r = f.insert(ms[2]);  // far older than the 5 cached entries
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, InsertOutcome::kDroppedTooOld);
  EXPECT_EQ(f.dropped_too_old(), 1u);
  expect_same(f.latest(), before, 0.0);
  // Inside the cache window: reordered.
  PositionMeasurement m = ms.back();
  m.time -= 0.3;
  r = f.insert(m);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, InsertOutcome::kReordered);
  // Reset: starts again.
  f.reset(model.initial_state(Eigen::Vector3d::Zero(), 100.0));
  EXPECT_EQ(f.size(), 0u);
  EXPECT_EQ(*f.insert(ms.back()), InsertOutcome::kDroppedTooOld);
}

TEST(OutOfSequence, RejectsBadInputWithoutChangingState) {
  const ExponentialDecelerationModel model;
  OutOfSequenceFilter f(model, model.initial_state(Eigen::Vector3d::Zero(), 0.0));
  PositionMeasurement m;
  m.time = 1.0;
  m.R = Eigen::Matrix3d::Identity();
  m.z = Eigen::Vector3d(NAN, 0, 0);
  EXPECT_EQ(f.insert(m).status().code(), StatusCode::kInvalidArgument);
  m.z.setZero();
  m.R(0, 0) = -1;
  EXPECT_EQ(f.insert(m).status().code(), StatusCode::kInvalidArgument);
  m.R = Eigen::Matrix3d::Identity();
  m.time = INFINITY;
  EXPECT_EQ(f.insert(m).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(f.size(), 0u);
  EXPECT_FALSE(OutOfSequenceFilter::create(model, model.initial_state(Eigen::Vector3d::Zero(), 0), {0, {}}).ok());
  EXPECT_FALSE(OutOfSequenceFilter::create(model, model.initial_state(Eigen::Vector3d::Zero(), 0), {10, 2.0}).ok());
}

}  // namespace
}  // namespace mcdt::estimation
