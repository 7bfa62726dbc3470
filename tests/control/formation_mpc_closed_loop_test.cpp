// formation_mpc in closed loop with sim_world's flight model (a velocity loop with a lag
// the MPC does not model) and person motion: convergence from random starts, spacing
// over 100 randomised runs, the person in every camera, the bearing spread held.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "formation_closed_loop.hpp"

namespace {

using namespace mcdt::control::loop;

/// Random starts: `n` robots at 3..20 m from the person, altitude 3..14 m, any heading,
/// at least `min_gap` m apart.
std::vector<mcdt::geometry::Pose> random_starts(int n, std::mt19937_64& rng, double min_gap) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<mcdt::geometry::Pose> out;
  while (static_cast<int>(out.size()) < n) {
    mcdt::geometry::Pose p = pose_on_circle(2 * M_PI * u(rng), 3 + 17 * u(rng), 3 + 11 * u(rng));
    p.rpy.z() = M_PI * (2 * u(rng) - 1);
    bool clear = true;
    for (const auto& q : out) clear = clear && (q.position - p.position).norm() >= min_gap;
    if (clear) out.push_back(p);
  }
  return out;
}

TEST(FormationMpcClosedLoop, ConvergesToTheFormationFromRandomStarts) {
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(100 + seed);
    Config c;
    c.robots = 2 + seed % 2;
    c.person.scenario = "stationary";
    c.duration = 25.0;
    c.seed = seed;
    c.starts = random_starts(c.robots, rng, 3.0);
    const Result r = Harness(c).run();
    ASSERT_TRUE(r.commands_in_bounds) << "seed " << seed;
    for (int i = 0; i < c.robots; ++i) {
      // Averages over the last 2 s; the reported pose has 0.25 m noise, the track 0.15 m.
      EXPECT_LT(r.distance_error[i], 0.5) << "seed " << seed << " robot " << i;
      EXPECT_LT(r.altitude_error[i], 0.3) << "seed " << seed << " robot " << i;
      EXPECT_LT(r.yaw_error[i] * 180 / M_PI, 5.0) << "seed " << seed << " robot " << i;
    }
    // Spread: 360/N capped at 90 deg -> 90 deg between neighbours for 2 and 3 robots.
    EXPECT_GT(r.separation.back(), 85.0) << "seed " << seed;
    EXPECT_GE(r.min_distance, 2.0) << "seed " << seed;
  }
}

TEST(FormationMpcClosedLoop, HundredRandomisedRunsKeepTheRobotsTwoMetresApart) {
  // Random walk at 1.6 m/s turning every 2 s (the scenario), 2-4 robots starting
  // on the 8 m circle at random bearings, some within the 4 m repulsion radius.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 1e9;
  for (int seed = 0; seed < 100; ++seed) {
    std::mt19937_64 rng(5000 + seed);
    Config c;
    c.robots = 2 + seed % 3;
    c.duration = 30.0;
    c.seed = seed;
    while (static_cast<int>(c.starts.size()) < c.robots) {
      const auto p = pose_on_circle(2 * M_PI * u(rng), 8.0, 8.0);
      bool clear = true;
      for (const auto& q : c.starts) clear = clear && (q.position - p.position).norm() >= 2.5;
      if (clear) c.starts.push_back(p);
    }
    const Result r = Harness(c).run();
    EXPECT_GE(r.min_distance, 2.0) << "seed " << seed << " robots " << c.robots;
    EXPECT_TRUE(r.commands_in_bounds) << "seed " << seed;
    EXPECT_EQ(r.counters.solver_failures, 0u) << "seed " << seed;
    worst = std::min(worst, r.min_distance);
  }
  RecordProperty("worst_min_distance_m", std::to_string(worst));
}

TEST(FormationMpcClosedLoop, ThePersonStaysInEveryCameraWhileWalking) {
  // The paper's square at 1 m/s and the 1.6 m/s random walk, two robots, 60 s each.
  long frames = 0, in_view = 0;
  for (int seed = 0; seed < 10; ++seed) {
    Config c;
    c.duration = 60.0;
    c.seed = seed;
    if (seed % 2 == 0) c.person = {"square", {0.0, 0.0}, 1.0, 3.0, 4.0};
    const Result r = Harness(c).run();
    EXPECT_GE(double(r.frames_in_view) / r.frames, 0.97) << "seed " << seed;
    frames += r.frames;
    in_view += r.frames_in_view;
  }
  EXPECT_GE(double(in_view) / frames, 0.99);  // the criterion, pooled over 48000 robot-frames
}

TEST(FormationMpcClosedLoop, HoldsTheBearingSpreadOfTwoRobotsInTheRandomWalk) {
  // The failure of the proportional `formation`: the separation collapsed to a
  // few degrees. Here it must stay at 60 deg or more 95 % of the time after the first 5 s.
  for (int seed = 0; seed < 10; ++seed) {
    Config c;
    c.duration = 60.0;
    c.seed = 300 + seed;
    const Result r = Harness(c).run();
    long held = 0, counted = 0;
    for (std::size_t k = 200; k < r.separation.size(); ++k, ++counted) held += r.separation[k] >= 60.0;
    EXPECT_GE(double(held) / counted, 0.95) << "seed " << c.seed;
  }
}

}  // namespace
