// Filter consistency: NEES of the fused position and NIS over 50 seeded Monte-Carlo runs
// of a simulated two-sensor walk, inside the two-sided 95 % chi-square band; and the same
// test failing for mis-tuned filters (so it can fail).

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "mcdt/estimation/chi_square.hpp"
#include "mcdt/estimation/decelerating_model.hpp"
#include "mcdt/estimation/kalman.hpp"

namespace mcdt::estimation {
namespace {

constexpr int kRuns = 50;
constexpr double kDuration = 30.0;

/// A measurement covariance elongated along the line of sight from `sensor` to `p`, as a
/// box measurement is (depth 10 % of range, lateral 0.15 m).
Eigen::Matrix3d view_covariance(const Eigen::Vector3d& sensor, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = (p - sensor).normalized();
  const double range = (p - sensor).norm();
  const double sa = 0.10 * range, sl = 0.15;
  return sl * sl * Eigen::Matrix3d::Identity() + (sa * sa - sl * sl) * d * d.transpose();
}

struct Sensor {
  Eigen::Vector3d position;
  double period, offset;
};

struct Curves {
  std::vector<double> nees;  // per fused-estimate time, averaged over runs
  std::vector<double> nis;   // per update index, averaged over runs
};

/// Simulates kRuns walks; the truth integrates the continuous model in 1 ms steps.
Curves simulate(double filter_q_scale, double filter_r_scale, uint64_t seed) {
  const ExponentialDecelerationModel truth_model;
  DeceleratingModelParams fp;
  fp.velocity_noise *= filter_q_scale;
  const ExponentialDecelerationModel filter_model(fp);
  const Sensor sensors[2] = {{{-8, 0, 8}, 0.25, 0.0}, {{0, 8, 8}, 0.25, 0.11}};
  // Merge both sensors' capture times in time order.
  struct Event { double t; int sensor; };
  std::vector<Event> events;
  for (int s = 0; s < 2; ++s)
    for (double t = sensors[s].offset + sensors[s].period; t <= kDuration; t += sensors[s].period)
      events.push_back({t, s});
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });

  Curves c;
  c.nees.assign(events.size(), 0.0);
  c.nis.assign(events.size(), 0.0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  const double lambda = truth_model.lambda();
  const Eigen::Vector3d q = truth_model.params().velocity_noise;
  for (int run = 0; run < kRuns; ++run) {
    // Truth starts from the filter's prior: x0 ~ N(m0, P0).
    PersonState est = filter_model.initial_state({0, 0, 0.85}, 0.0);
    Vector6d x;
    const Vector6d sd = est.covariance.diagonal().cwiseSqrt();
    for (int i = 0; i < 6; ++i) x[i] = est.mean[i] + sd[i] * n01(rng);
    double t = 0;
    const double h = 1e-3;
    for (size_t k = 0; k < events.size(); ++k) {
      // Truth: Euler-Maruyama of dv = -lambda v dt + dW, dp = v dt.
      while (t + 0.5 * h < events[k].t) {
        for (int i = 0; i < 3; ++i) {
          const double dw = std::sqrt(q[i] * h) * n01(rng);
          x[i] += x[3 + i] * h + 0.5 * dw * h;
          x[3 + i] += -lambda * x[3 + i] * h + dw;
        }
        t += h;
      }
      const Sensor& s = sensors[events[k].sensor];
      const Eigen::Matrix3d R = view_covariance(s.position, x.head<3>());
      Eigen::LLT<Eigen::Matrix3d> llt(R);
      const Eigen::Vector3d z = x.head<3>() + Eigen::Matrix3d(llt.matrixL()) *
                                                  Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      EXPECT_TRUE(filter_model.predict(est, events[k].t).ok());
      auto rep = update_position(est, z, R * filter_r_scale);
      EXPECT_TRUE(rep.ok());
      c.nis[k] += rep->nis / kRuns;
      const Eigen::Vector3d e = est.mean.head<3>() - x.head<3>();
      c.nees[k] += mahalanobis_squared<3>(e, est.covariance.topLeftCorner<3, 3>()) / kRuns;
    }
  }
  return c;
}

double fraction_inside(const std::vector<double>& v, const ChiSquareBand& b, size_t skip) {
  size_t in = 0;
  for (size_t i = skip; i < v.size(); ++i) in += b.contains(v[i]);
  return double(in) / double(v.size() - skip);
}

double average(const std::vector<double>& v, size_t skip) {
  double s = 0;
  for (size_t i = skip; i < v.size(); ++i) s += v[i];
  return s / double(v.size() - skip);
}

TEST(Consistency, NeesAndNisInsideTheChiSquareBand) {
  const Curves c = simulate(1.0, 1.0, 7);
  const ChiSquareBand band = average_chi_square_band(3, kRuns, 0.95);
  const double f_nees = fraction_inside(c.nees, band, 0), f_nis = fraction_inside(c.nis, band, 0);
  std::printf("[ consistency ] %d runs, %zu fused updates each; 95 %% band for the average of %d "
              "chi2(3): [%.3f, %.3f]\n  NEES: %.1f %% of steps inside, time-average %.3f\n  NIS:  "
              "%.1f %% inside, time-average %.3f\n", kRuns, c.nees.size(), kRuns, band.lower,
              band.upper, 100 * f_nees, average(c.nees, 0), 100 * f_nis, average(c.nis, 0));
  // 95 % of the steps are expected inside; allow for the steps' correlation.
  EXPECT_GE(f_nees, 0.90);
  EXPECT_GE(f_nis, 0.90);
  // Over all steps, the average is close to the dimension 3.
  EXPECT_NEAR(average(c.nees, 0), 3.0, 0.3);
  EXPECT_NEAR(average(c.nis, 0), 3.0, 0.3);
}

TEST(Consistency, MisTunedFiltersFailTheSameTest) {
  const ChiSquareBand band = average_chi_square_band(3, kRuns, 0.95);
  // Overconfident: process noise 10x too small -> NEES above the band.
  const Curves over = simulate(0.1, 1.0, 7);
  // Pessimistic: R 4x too large -> NEES below the band.
  const Curves pess = simulate(1.0, 4.0, 7);
  const size_t skip = over.nees.size() / 4;  // after the initial transient
  std::printf("[ consistency ] q/10: NEES avg %.2f, %.1f %% inside; R*4: NEES avg %.2f, %.1f %% inside\n",
              average(over.nees, skip), 100 * fraction_inside(over.nees, band, skip),
              average(pess.nees, skip), 100 * fraction_inside(pess.nees, band, skip));
  EXPECT_LT(fraction_inside(over.nees, band, skip), 0.5);
  EXPECT_LT(fraction_inside(pess.nees, band, skip), 0.5);
}

}  // namespace
}  // namespace mcdt::estimation
