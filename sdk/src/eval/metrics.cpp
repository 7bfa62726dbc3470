#include "mcdt/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace mcdt::eval {

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double mean_square(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double x : v) s += x * x;
  return s / static_cast<double>(v.size());
}

namespace {
ReferenceErrors errors_to(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& ref) {
  ReferenceErrors out;
  out.errors_2d.reserve(est.size());
  out.errors_3d.reserve(est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Eigen::Vector3d d = est[i] - ref[i];
    out.errors_2d.push_back(d.head<2>().norm());
    out.errors_3d.push_back(d.norm());
  }
  return out;
}
}  // namespace

Eigen::Vector3d mean_point(const std::vector<Eigen::Vector3d>& estimates) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& e : estimates) m += e;
  return estimates.empty() ? m : Eigen::Vector3d(m / static_cast<double>(estimates.size()));
}

ReferenceErrors mean_point_errors(const std::vector<Eigen::Vector3d>& estimates) {
  if (estimates.empty()) return {};
  return errors_to(estimates, std::vector<Eigen::Vector3d>(estimates.size(), mean_point(estimates)));
}

Eigen::Vector3d Square::closest_point(const Eigen::Vector3d& p) const {
  const double h = side / 2;
  const Eigen::Vector2d q = p.head<2>() - center;
  // Clamp into the square, then push to the nearest edge when inside.
  Eigen::Vector2d c(std::clamp(q.x(), -h, h), std::clamp(q.y(), -h, h));
  if (std::abs(q.x()) < h && std::abs(q.y()) < h) {
    const double dx = h - std::abs(q.x()), dy = h - std::abs(q.y());
    if (dx < dy)
      c.x() = std::copysign(h, q.x() == 0 ? 1.0 : q.x());
    else
      c.y() = std::copysign(h, q.y() == 0 ? 1.0 : q.y());
  }
  return {center.x() + c.x(), center.y() + c.y(), z};
}

SquareFit fit_square(const std::vector<Eigen::Vector3d>& estimates, double side) {
  SquareFit best;
  best.square.side = side;
  if (estimates.empty()) return best;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& e : estimates) centroid += e;
  centroid /= static_cast<double>(estimates.size());

  double best_cost = std::numeric_limits<double>::infinity();
  const double h = side / 2;
  // Starts: the centroid and the centroid shifted by half a side in each direction (the
  // closest-point iteration is a local method; a walk that covers the outline unevenly
  // biases the centroid).
  const Eigen::Vector2d offsets[5] = {{0, 0}, {h, 0}, {-h, 0}, {0, h}, {0, -h}};
  for (const auto& off : offsets) {
    Square sq{centroid.head<2>() + off, centroid.z(), side};
    double cost = std::numeric_limits<double>::infinity();
    int it = 0;
    for (; it < 200; ++it) {
      Eigen::Vector3d shift = Eigen::Vector3d::Zero();
      double c = 0;
      for (const auto& e : estimates) {
        const Eigen::Vector3d d = e - sq.closest_point(e);
        shift += d;
        c += d.squaredNorm();
      }
      shift /= static_cast<double>(estimates.size());
      c /= static_cast<double>(estimates.size());
      sq.center += shift.head<2>();
      sq.z += shift.z();
      const bool converged = shift.norm() < 1e-9 || std::abs(cost - c) < 1e-14;
      cost = c;
      if (converged) break;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best.square = sq;
      best.iterations = it;
    }
  }
  std::vector<Eigen::Vector3d> ref;
  ref.reserve(estimates.size());
  for (const auto& e : estimates) ref.push_back(best.square.closest_point(e));
  best.errors = errors_to(estimates, ref);
  return best;
}

ReferenceErrors truth_errors(const std::vector<Eigen::Vector3d>& estimates, const std::vector<Eigen::Vector3d>& truth) {
  if (estimates.size() != truth.size()) return {};
  return errors_to(estimates, truth);
}

std::vector<double> position_nees(const std::vector<Eigen::Vector3d>& estimates,
                                  const std::vector<Eigen::Matrix3d>& covariances,
                                  const std::vector<Eigen::Vector3d>& truth) {
  std::vector<double> out;
  const std::size_t n = std::min({estimates.size(), covariances.size(), truth.size()});
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::LDLT<Eigen::Matrix3d> ldlt(covariances[i]);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) continue;
    const Eigen::Vector3d e = estimates[i] - truth[i];
    out.push_back(e.dot(ldlt.solve(e)));
  }
  return out;
}

}  // namespace mcdt::eval
