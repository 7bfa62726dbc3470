#include "mcdt/geometry/box_measurement.hpp"

#include <array>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "geometry/detail/psd_sqrt.hpp"
#include "geometry/detail/quick_checks.hpp"
#include "mcdt/estimation/covariance.hpp"
#include "mcdt/geometry/pinhole.hpp"

namespace mcdt::geometry {

namespace {

constexpr double kMinDepth = 1e-6;  // m, "in front of the camera"

/// A fixed camera: world -> pixel with the Jacobian w.r.t. the world point.
struct CameraView {
  const CameraIntrinsics& K;
  Eigen::Matrix3d R_CW;
  Eigen::Vector3d C;

  CameraView(const CameraIntrinsics& K_, const Pose& pose, const CameraMount& mount) : K(K_) {
    const RigidTransform T = camera_in_world(pose, mount);
    R_CW = T.R.transpose();
    C = T.t;
  }
  /// false when not in front of the camera.
  bool project(const Eigen::Vector3d& X, Eigen::Vector2d* uv, Eigen::Matrix<double, 2, 3>* J,
               double* depth = nullptr) const {
    const Eigen::Vector3d Xc = R_CW * (X - C);
    if (depth) *depth = Xc.z();
    if (!(Xc.z() > kMinDepth)) return false;
    Eigen::Matrix<double, 2, 3> Jc;
    *uv = project_camera_point(K, Xc, J ? &Jc : nullptr);
    if (J) *J = Jc * R_CW;
    return true;
  }
};

Status no_solution(const std::string& why) {
  return InvalidArgument("box_to_world: no valid person position for this box: " + why);
}

}  // namespace

EdgeVariances edge_variances(const BoundingBox& box, const ImageRect& roi,
                             const EdgeNoiseModel& m) {
  const double h2 = roi.height * roi.height, w2 = roi.width * roi.width;
  const double tol = m.truncation_tolerance_px;
  EdgeVariances v;
  v.top_truncated = box.top <= roi.top() + tol;
  v.bottom_truncated = box.bottom >= roi.bottom() - tol;
  v.left_truncated = box.left <= roi.left() + tol;
  v.right_truncated = box.right >= roi.right() - tol;
  const double bh2 = box.height() * box.height(), bw2 = box.width() * box.width();
  v.top = v.top_truncated ? h2 / 4 : m.rel_var_top * h2 + m.box_rel_var_top * bh2;
  v.bottom = v.bottom_truncated ? h2 / 4 : m.rel_var_bottom * h2 + m.box_rel_var_bottom * bh2;
  v.left = v.left_truncated ? w2 / 4 : m.rel_var_left * w2 + m.box_rel_var_left * bw2;
  v.right = v.right_truncated ? w2 / 4 : m.rel_var_right * w2 + m.box_rel_var_right * bw2;
  return v;
}

Result<Eigen::Vector3d> solve_person_centroid(const BoundingBox& box, double H,
                                              const CameraIntrinsics& K, const Pose& pose,
                                              const CameraMount& mount) {
  if (!(box.bottom > box.top)) return no_solution("bottom edge not below the top edge");
  if (!(H > 0)) return no_solution("person height <= 0");
  const CameraView cam(K, pose, mount);
  const double uc = box.center_u();
  // 1) Start: least-squares meeting of the head ray and the feet ray through the centre
  //    column, s_h d_h - s_f d_f = H e_z (rays scaled to unit depth, so s is the depth).
  auto rh = pixel_to_camera_ray(K, {uc, box.top});
  auto rf = pixel_to_camera_ray(K, {uc, box.bottom});
  if (!rh || !rf) return no_solution("the distortion cannot be inverted at the box edges");
  const Eigen::Matrix3d R_WC = cam.R_CW.transpose();
  const Eigen::Vector3d dh = R_WC * (*rh), df = R_WC * (*rf);
  const double a11 = dh.dot(dh), a12 = -dh.dot(df), a22 = df.dot(df);
  const double b1 = H * dh.z(), b2 = -H * df.z();
  const double det = a11 * a22 - a12 * a12;
  if (!(det > 1e-18 * a11 * a22)) return no_solution("head and feet rays are parallel");
  const double sh = (a22 * b1 - a12 * b2) / det;
  const double sf = (a11 * b2 - a12 * b1) / det;
  if (!(sh > kMinDepth) || !(sf > kMinDepth)) {
    return no_solution(
        "the head and feet rays meet a vertical segment only behind the camera (box top "
        "not above the person's feet in this view, e.g. past the nadir in a steep view)");
  }
  Eigen::Vector3d P = cam.C + 0.5 * (sh * dh + sf * df);
  // 2) Newton on F(P) = [v(P + H/2 e_z) - top, v(P - H/2 e_z) - bottom, u(P) - uc].
  const Eigen::Vector3d half(0, 0, 0.5 * H);
  auto residual = [&](const Eigen::Vector3d& X, Eigen::Vector3d* F, Eigen::Matrix3d* J) {
    Eigen::Vector2d ph, pf, pc;
    Eigen::Matrix<double, 2, 3> Jh, Jf, Jc;
    if (!cam.project(X + half, &ph, J ? &Jh : nullptr) ||
        !cam.project(X - half, &pf, J ? &Jf : nullptr) ||
        !cam.project(X, &pc, J ? &Jc : nullptr)) {
      return false;
    }
    *F = Eigen::Vector3d(ph.y() - box.top, pf.y() - box.bottom, pc.x() - uc);
    if (J) {
      J->row(0) = Jh.row(1);
      J->row(1) = Jf.row(1);
      J->row(2) = Jc.row(0);
    }
    return F->allFinite();
  };
  Eigen::Vector3d F;
  Eigen::Matrix3d J;
  if (!residual(P, &F, &J)) return no_solution("the start point is not in front of the camera");
  double err = F.squaredNorm();
  for (int it = 0; it < 50 && err > 1e-20; ++it) {
    Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    if (!lu.isInvertible()) return no_solution("degenerate geometry (singular Jacobian)");
    const Eigen::Vector3d step = lu.solve(F);
    double t = 1.0;
    bool improved = false;
    Eigen::Vector3d Pn, Fn;
    Eigen::Matrix3d Jn;
    for (int k = 0; k < 40; ++k) {
      Pn = P - t * step;
      if (residual(Pn, &Fn, &Jn) && Fn.squaredNorm() < err) {
        improved = true;
        break;
      }
      t *= 0.5;
    }
    if (!improved) break;
    P = Pn;
    F = Fn;
    J = Jn;
    err = F.squaredNorm();
  }
  if (!(F.cwiseAbs().maxCoeff() < 1e-6)) {
    return no_solution("Newton did not converge (residual " +
                       std::to_string(F.cwiseAbs().maxCoeff()) + " px)");
  }
  return P;
}

namespace {

/// Inputs of the solve as one vector: [top, bottom, left, right, H, pose(6), mount(6)].
constexpr int kNumInputs = 17;
using InputVector = Eigen::Matrix<double, kNumInputs, 1>;

Result<Eigen::Vector3d> solve_at(const InputVector& x, const CameraIntrinsics& K,
                                 const CameraMount& mount, bool use_mount) {
  BoundingBox b{x[0], x[1], x[2], x[3]};
  Pose p;
  p.position = x.segment<3>(5);
  p.rpy = x.segment<3>(8);
  if (!use_mount) return solve_person_centroid(b, x[4], K, p, mount);
  CameraMount m = mount;
  m.t_BC += x.segment<3>(11);
  m.R_BC = rotation_from_vector(x.segment<3>(14)) * mount.R_BC;
  return solve_person_centroid(b, x[4], K, p, m);
}

}  // namespace

Result<WorldMeasurement> box_to_world(const BoundingBox& box, const EdgeVariances& ev,
                                      const CameraIntrinsics& K, const CameraMount& mount,
                                      const PoseWithCovariance& robot,
                                      const PersonHeightPrior& height,
                                      const BoxToWorldOptions& options) {
  // ---- validate -----------------------------------------------------------------
  MCDT_RETURN_IF_ERROR(detail::quick_check_intrinsics(K).with_context("box_to_world"));
  MCDT_RETURN_IF_ERROR(validate_box(box, K.width, K.height).with_context("box_to_world"));
  {
    const double v[] = {ev.top, ev.bottom, ev.left, ev.right};
    for (double x : v) {
      if (!std::isfinite(x) || x < 0) {
        return InvalidArgument("box_to_world: edge variances must be finite and >= 0 px^2 "
                               "(use edge_variances(box, roi))");
      }
    }
  }
  if (!std::isfinite(height.mean) || !(height.mean > 0) || !std::isfinite(height.stddev) ||
      height.stddev < 0) {
    return InvalidArgument("box_to_world: person height prior needs mean > 0 and stddev >= 0 (m)");
  }
  MCDT_RETURN_IF_ERROR(validate_pose(robot).with_context("box_to_world"));
  MCDT_RETURN_IF_ERROR(mount.validate().with_context("box_to_world"));

  // ---- point solution -----------------------------------------------------------
  const bool use_mount = mount.covariance.has_value() && !mount.covariance->isZero(0);
  InputVector x0 = InputVector::Zero();
  x0 << box.top, box.bottom, box.left, box.right, height.mean, robot.pose.position,
      robot.pose.rpy, Eigen::Matrix<double, 6, 1>::Zero();
  auto p0 = solve_at(x0, K, mount, false);
  if (!p0) return p0.status();

  WorldMeasurement out;
  out.point = *p0;
  {
    const Eigen::Vector3d Xc = camera_in_world(robot.pose, mount).inverse().apply(*p0);
    out.depth = Xc.z();
  }

  // Square root of the input covariance, column by column (block diagonal).
  Eigen::Matrix<double, kNumInputs, kNumInputs> L = Eigen::Matrix<double, kNumInputs, kNumInputs>::Zero();
  L(0, 0) = std::sqrt(ev.top);
  L(1, 1) = std::sqrt(ev.bottom);
  L(2, 2) = std::sqrt(ev.left);
  L(3, 3) = std::sqrt(ev.right);
  L(4, 4) = height.stddev;
  L.block<6, 6>(5, 5) = detail::psd_sqrt<6>(robot.covariance);
  if (use_mount) L.block<6, 6>(11, 11) = detail::psd_sqrt<6>(*mount.covariance);

  bool unscented_ok = options.propagation == Propagation::kUnscented;
  Eigen::Vector3d mean = *p0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  if (unscented_ok) {
    // Per-axis 3-point rule: points x0, x0 +- sqrt(3) L_i with weights 2/3, 1/6, 1/6.
    const double spread = std::sqrt(3.0);
    for (int i = 0; i < kNumInputs && unscented_ok; ++i) {
      if (L.col(i).isZero(0)) continue;
      auto fp = solve_at(x0 + spread * L.col(i), K, mount, use_mount);
      auto fm = solve_at(x0 - spread * L.col(i), K, mount, use_mount);
      if (!fp || !fm) {
        unscented_ok = false;
        break;
      }
      const Eigen::Vector3d dp = *fp - *p0, dm = *fm - *p0;
      const Eigen::Vector3d b = (dp + dm) / 6.0;  // this axis' shift of the mean
      mean += b;
      cov += (dp - b) * (dp - b).transpose() / 6.0 + (dm - b) * (dm - b).transpose() / 6.0 +
             (2.0 / 3.0) * b * b.transpose();
    }
  }
  if (unscented_ok) {
    out.propagation_used = Propagation::kUnscented;
  } else if (options.propagation == Propagation::kUnscented && !options.allow_first_order_fallback) {
    return no_solution(
        "the box is too uncertain for the height prior (a sigma point at +-sqrt(3) sd has no "
        "solution: truncated top/bottom edge, or a view close to the nadir vanishing point)");
  } else {
    // First order: F(P, x) = 0 => dP/dx = -(dF/dP)^-1 dF/dx.
    const Eigen::Vector3d half(0, 0, 0.5 * height.mean);
    ProjectionJacobians jh, jf, jc;
    auto ph = project_world_point(K, robot.pose, mount, *p0 + half, &jh);
    auto pf = project_world_point(K, robot.pose, mount, *p0 - half, &jf);
    auto pc = project_world_point(K, robot.pose, mount, *p0, &jc);
    if (!ph || !pf || !pc) return no_solution("solution not in front of the camera");
    Eigen::Matrix3d JP;
    JP.row(0) = jh.d_point.row(1);
    JP.row(1) = jf.d_point.row(1);
    JP.row(2) = jc.d_point.row(0);
    Eigen::Matrix<double, 3, kNumInputs> Jx = Eigen::Matrix<double, 3, kNumInputs>::Zero();
    Jx(0, 0) = -1;
    Jx(1, 1) = -1;
    Jx(2, 2) = -0.5;
    Jx(2, 3) = -0.5;
    Jx(0, 4) = 0.5 * jh.d_point(1, 2);
    Jx(1, 4) = -0.5 * jf.d_point(1, 2);
    Jx.block<1, 6>(0, 5) = jh.d_pose.row(1);
    Jx.block<1, 6>(1, 5) = jf.d_pose.row(1);
    Jx.block<1, 6>(2, 5) = jc.d_pose.row(0);
    Jx.block<1, 6>(0, 11) = jh.d_mount.row(1);
    Jx.block<1, 6>(1, 11) = jf.d_mount.row(1);
    Jx.block<1, 6>(2, 11) = jc.d_mount.row(0);
    Eigen::FullPivLU<Eigen::Matrix3d> lu(JP);
    if (!lu.isInvertible()) return no_solution("degenerate geometry (singular Jacobian)");
    const Eigen::Matrix<double, 3, kNumInputs> G = -lu.solve(Jx);
    const Eigen::Matrix<double, 3, kNumInputs> GL = G * L;
    cov = GL * GL.transpose();
    mean = *p0;
    out.propagation_used = Propagation::kFirstOrder;
  }
  out.Q = 0.5 * (cov + cov.transpose());
  switch (options.mean) {
    case MeasurementMean::kPropagated: out.z = mean; break;
    case MeasurementMean::kPoint: out.z = *p0; break;
    case MeasurementMean::kDebiased: out.z = 2.0 * (*p0) - mean; break;
  }
  if (!out.z.allFinite() || !out.Q.allFinite()) {
    return Internal("box_to_world: non-finite result; please report the inputs");
  }
  return out;
}

}  // namespace mcdt::geometry
