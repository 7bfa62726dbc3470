#include "person_motion.hpp"

#include <cmath>

namespace mcdt::sim {

Result<PersonMotion> PersonMotion::create(const PersonMotionParams& p, std::uint64_t seed) {
  if (p.scenario != "stationary" && p.scenario != "square" && p.scenario != "random_walk")
    return InvalidArgument("scenario '" + p.scenario + "': expected stationary, square or random_walk");
  if (!(p.speed >= 0 && p.speed < 10)) return InvalidArgument("person speed must be in [0, 10) m/s");
  if (!(p.square_side > 0)) return InvalidArgument("square_side must be > 0 m");
  if (!(p.turn_interval > 0)) return InvalidArgument("turn_interval must be > 0 s");
  PersonMotion m;
  m.p_ = p;
  m.rng_.seed(seed);
  m.pos_ = p.start;
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  m.heading_ = angle(m.rng_);
  std::exponential_distribution<double> wait(1.0 / p.turn_interval);
  m.next_turn_ = wait(m.rng_);
  m.step(0.0);
  return m;
}

void PersonMotion::step(double dt) {
  t_ += dt;
  if (p_.scenario == "stationary") {
    vel_.setZero();
    return;
  }
  if (p_.scenario == "square") {
    // Corners counter-clockwise: start, +east, +north, -east. Velocity is constant on a
    // side; corners are sharp, as in the paper's walked outline.
    path_s_ += p_.speed * dt;
    const double side = p_.square_side;
    const double s = std::fmod(path_s_, 4 * side);
    const int leg = static_cast<int>(s / side);
    const double along = s - leg * side;
    static const Eigen::Vector2d dirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    Eigen::Vector2d corner = p_.start;
    for (int i = 0; i < leg; ++i) corner += side * dirs[i];
    pos_ = corner + along * dirs[leg];
    vel_ = p_.speed * dirs[leg];
    return;
  }
  // Random walk: constant speed, a new heading (within +-90 deg) at exponential times.
  while (t_ >= next_turn_) {
    std::uniform_real_distribution<double> turn(-M_PI / 2, M_PI / 2);
    std::exponential_distribution<double> wait(1.0 / p_.turn_interval);
    heading_ += turn(rng_);
    next_turn_ += wait(rng_);
  }
  vel_ = p_.speed * Eigen::Vector2d(std::cos(heading_), std::sin(heading_));
  pos_ += vel_ * dt;
}

}  // namespace mcdt::sim
