#pragma once
// How the simulated person moves: standing still, walking the outline of a north-aligned
// square, or a random walk at walking speed. Deterministic for a given seed.

#include <random>
#include <string>

#include <Eigen/Core>

#include <mcdt/status.hpp>

namespace mcdt::sim {

struct PersonMotionParams {
  std::string scenario = "stationary";  ///< stationary | square | random_walk
  Eigen::Vector2d start{0.0, 0.0};      ///< ground position at t = 0 (m, ENU)
  double speed = 1.0;                   ///< walking speed, m/s
  double square_side = 3.0;             ///< m, north-aligned, walked counter-clockwise from start
  double turn_interval = 4.0;           ///< random walk: mean seconds between heading changes
};

/// Ground-plane position and velocity of the person over time.
class PersonMotion {
 public:
  static Result<PersonMotion> create(const PersonMotionParams& p, std::uint64_t seed);

  /// Advances by dt seconds.
  void step(double dt);
  Eigen::Vector2d position() const { return pos_; }
  Eigen::Vector2d velocity() const { return vel_; }

 private:
  PersonMotionParams p_;
  std::mt19937_64 rng_;
  Eigen::Vector2d pos_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d vel_ = Eigen::Vector2d::Zero();
  double path_s_ = 0.0;  // square: arc length walked
  double heading_ = 0.0; // random walk
  double next_turn_ = 0.0;
  double t_ = 0.0;
};

}  // namespace mcdt::sim
