#include "mcdt/estimation/box_update.hpp"

namespace mcdt::estimation {

Result<UpdateReport<3>> update_with_box(PersonState& s, const geometry::BoxObservation& observation,
                                        const ChiSquareGate* gate, const BoxUpdateOptions& options) {
  auto linearise = [&](const PersonState::Vector& x) -> Result<Linearisation<6, 3>> {
    auto pred = geometry::predict_box(observation, x.head<3>());
    if (!pred) return pred.status().with_context("update_with_box");
    Linearisation<6, 3> l{pred->innovation(), Eigen::Matrix<double, 3, 6>::Zero(), pred->noise};
    l.H.leftCols<3>() = pred->d_centroid;
    return l;
  };
  return iterated_ekf_update<6, 3>(s, linearise, gate, options.max_iterations, options.tolerance);
}

}  // namespace mcdt::estimation
