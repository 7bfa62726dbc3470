#include "mcdt/estimation/box_update.hpp"

#include <algorithm>
#include <optional>

namespace mcdt::estimation {

Result<UpdateReport<3>> update_with_box(PersonState& s, const geometry::BoxObservation& observation,
                                        const ChiSquareGate* gate, const BoxUpdateOptions& options) {
  using H3 = Eigen::Matrix<double, 3, 6>;
  const PersonState prior = s;
  PersonState it = prior;
  std::optional<UpdateReport<3>> first;
  const int iterations = std::max(1, options.max_iterations);
  for (int i = 0; i < iterations; ++i) {
    auto pred = geometry::predict_box(observation, it.mean.head<3>());
    if (!pred) return pred.status().with_context("update_with_box");
    H3 H = H3::Zero();
    H.leftCols<3>() = pred->d_centroid;
    // Innovation of the linearisation at it.mean, moved to the prior: y - h(x_i) - H (x0 - x_i).
    const Eigen::Vector3d y = pred->innovation() - H * (prior.mean - it.mean);
    PersonState next = prior;
    auto rep = ekf_update<6, 3>(next, y, pred->noise, H, first ? nullptr : gate);
    if (!rep) return rep.status().with_context("update_with_box");
    if (!first) {
      first = *rep;
      if (!rep->accepted) return *rep;  // gated out: s unchanged
    }
    const double step = (next.mean.head<3>() - it.mean.head<3>()).norm();
    it = next;
    if (step < options.tolerance) break;
  }
  s = it;
  return *first;
}

}  // namespace mcdt::estimation
