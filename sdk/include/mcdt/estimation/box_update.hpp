#pragma once
/// \file
/// The person tracker's update with an image-space box observation
/// (geometry/box_observation.hpp): an iterated EKF on y = h(P) + e, so the track is
/// corrected where the detector's noise is Gaussian instead of through the heavy-tailed
/// 3D point of box_to_world (docs/math.md, "Image-space updates").
///
/// Iterated EKF (estimation::iterated_ekf_update, Gauss-Newton on the MAP cost): from the
/// prior x0, P,  x_{i+1} = x0 + K_i (y - h(x_i) - H_i (x0 - x_i)),  until the step is below
/// `tolerance` or `max_iterations` are done; Joseph form at the last linearisation; one
/// iteration is the plain EKF. The gate and the reported NIS use the prior's linearisation.
///
/// \code
///   auto r = estimation::update_with_box(state, observation, &gate);
///   if (!r) return r.status();            // e.g. the track is behind this camera
///   if (!r->accepted) ++gated_out;
/// \endcode

#include "mcdt/estimation/chi_square.hpp"
#include "mcdt/estimation/gaussian_state.hpp"
#include "mcdt/estimation/kalman.hpp"
#include "mcdt/geometry/box_observation.hpp"
#include "mcdt/status.hpp"

namespace mcdt::estimation {

struct BoxUpdateOptions {
  int max_iterations = 4;   ///< 1 = plain EKF
  double tolerance = 1e-4;  ///< m: stop when the position step is smaller
};

/// Updates the person state (position + velocity) with one box. Fails (state unchanged)
/// when the box cannot be predicted from the state (not in front of the camera) or an
/// input is NaN/inf.
Result<UpdateReport<3>> update_with_box(PersonState& s, const geometry::BoxObservation& observation,
                                        const ChiSquareGate* gate = nullptr,
                                        const BoxUpdateOptions& options = {});

}  // namespace mcdt::estimation
