#pragma once
/// \file
/// Self-pose bias correction (SPBC), METHOD.md Step 10, after Whitacre et al. 2009:
/// a Kalman filter on one robot's self-POSITION offset o (world ENU, m).
///
/// Sign convention (the same as mcdt::BiasEstimate):
///
///     reported position = true position + o,    corrected position = reported - o.
///
/// A measurement of the person made from the reported pose is displaced by +o (a
/// position offset of the camera translates the whole solve), so the person's own
/// measurement z and the fused estimate p observe the offset:  o ~ z_raw - p.  This is
/// the reference's pseudo-measurement  0 = o - (z - p)  with noise  P_pp + R_z  (the
/// fused position covariance plus the measurement's; their correlation through the
/// robot's own contribution to p is ignored, as in the reference).
///
/// Which p: when p is a track built WITHOUT this robot's measurements (a tracker of the
/// other robots' measurements; the spbc node's `reference` input), z and p are
/// independent, the noise P_pp + R_z is exact and the whole offset is observed - relative
/// to the robots that built p. When p is the fused track, it contains z's own share w, the
/// residual sees only (1 - w) of the offset (biased toward zero) and P_pp + R_z is wrong.
///
/// When the measurement was already made with a corrected pose (the pipeline applies
/// the current estimate before projecting, box_to_world's `bias` input), pass the offset
/// that was applied: z_raw = z + applied_offset, so the observation of o is
/// applied_offset + (z - p).
///
/// Model between updates, per axis: the offset decays to 10 % in T_o seconds and gains
/// variance q per second (a first-order Gauss-Markov process, discretised exactly):
///
///     b = 0.1^(dt / T_o),   o' = b o,   P' = b^2 P + q (1 - b^2) / (2 lambda),
///     lambda = ln(10) / T_o   (-> q dt for T_o = inf: a random walk).
///
/// Reference values: T_o = 30 s, q = 0.02 m^2/s per axis, P0 = diag(1, 1, 3) m^2.
///
/// \code
///   mcdt::estimation::PoseBiasFilter f;                // reference parameters, o = 0
///   f.reset(t0);
///   MCDT_RETURN_IF_ERROR(f.predict(t));
///   auto r = f.update(z, R_z, p, P_pp, applied_offset, &gate);
///   if (r && r->accepted) publish(f.offset(), f.covariance());
/// \endcode

#include <Eigen/Core>

#include "mcdt/estimation/chi_square.hpp"
#include "mcdt/estimation/kalman.hpp"
#include "mcdt/geometry/box_observation.hpp"
#include "mcdt/status.hpp"

namespace mcdt::estimation {

struct PoseBiasParams {
  /// T_o: seconds for the offset to decay to 10 % without updates; +inf: no decay.
  double decay_time = 30.0;
  /// q per axis, m^2/s: offset variance added per second.
  Eigen::Vector3d process_noise{0.02, 0.02, 0.02};
  /// Initial offset variances, m^2.
  Eigen::Vector3d initial_variance{1.0, 1.0, 3.0};
};

class PoseBiasFilter {
 public:
  /// Parameters are not checked here; use create() for untrusted input.
  explicit PoseBiasFilter(const PoseBiasParams& params = {});
  /// Checks T_o > 0 (inf allowed), finite q >= 0, finite initial variances > 0.
  static Result<PoseBiasFilter> create(const PoseBiasParams& params);

  const PoseBiasParams& params() const { return params_; }

  /// o = 0, P = diag(initial_variance), time t (s).
  void reset(double t);

  /// Decays the offset to time t. A t before the filter's time is ignored (the offset
  /// moves slowly; late data is not re-ordered here). InvalidArgument on NaN.
  Status predict(double t);

  /// The pseudo-measurement update (see the file comment). `z`, `R_z`: the robot's own
  /// measurement and its covariance; `p`, `P_pp`: the fused person position and its
  /// covariance at the measurement's time; `applied_offset`: the offset already
  /// subtracted from the pose that produced z (zero for a raw measurement). `gate`
  /// (optional) rejects by the NIS of the innovation, leaving the filter unchanged.
  /// InvalidArgument on NaN/inf or non-PSD covariances.
  Result<UpdateReport<3>> update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R_z,
                                 const Eigen::Vector3d& p, const Eigen::Matrix3d& P_pp,
                                 const Eigen::Vector3d& applied_offset = Eigen::Vector3d::Zero(),
                                 const ChiSquareGate* gate = nullptr);

  /// NIS the update would see, without changing anything (for nearest-neighbour choice).
  Result<double> nis(const Eigen::Vector3d& z, const Eigen::Matrix3d& R_z, const Eigen::Vector3d& p,
                     const Eigen::Matrix3d& P_pp,
                     const Eigen::Vector3d& applied_offset = Eigen::Vector3d::Zero()) const;

  /// The same observation in image space: the own box `obs` (box_to_world's, from the
  /// pose corrected by `applied_offset`) against the box that p predicts from the camera
  /// moved back by the offset not yet applied (o - applied_offset):
  ///
  ///     y = h(p; camera - (o - applied)) + e,   dh/do = dh/dP,   R = R_box + J P_pp J^T,
  ///
  /// R_box without the applied offset's covariance (geometry::PoseNoise). Where the box
  /// noise is Gaussian this has no depth bias; the 3D residual z - p inherits the 1/height
  /// conversion's heavy tail and its measurement-dependent weights (docs/math.md).
  /// OutOfRange when p is not in front of the camera.
  Result<UpdateReport<3>> update_box(const geometry::BoxObservation& obs, const Eigen::Vector3d& p,
                                     const Eigen::Matrix3d& P_pp,
                                     const Eigen::Vector3d& applied_offset = Eigen::Vector3d::Zero(),
                                     const ChiSquareGate* gate = nullptr);
  /// NIS update_box would see.
  Result<double> nis_box(const geometry::BoxObservation& obs, const Eigen::Vector3d& p,
                         const Eigen::Matrix3d& P_pp,
                         const Eigen::Vector3d& applied_offset = Eigen::Vector3d::Zero()) const;

  const Eigen::Vector3d& offset() const { return state_.mean; }
  const Eigen::Matrix3d& covariance() const { return state_.covariance; }
  double time() const { return state_.time; }
  std::size_t updates() const { return updates_; }

 private:
  PoseBiasParams params_;
  double lambda_ = 0;  ///< ln(10) / T_o, 0 for T_o = inf
  GaussianState<3> state_;
  std::size_t updates_ = 0;
};

}  // namespace mcdt::estimation
