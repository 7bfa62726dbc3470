#include "mcdt/geometry/pinhole.hpp"

#include <cmath>

#include <Eigen/LU>

namespace mcdt::geometry {

Eigen::Vector2d distort_normalized(const CameraIntrinsics& K, const Eigen::Vector2d& p,
                                   Eigen::Matrix2d* J) {
  const double x = p.x(), y = p.y();
  const double x2 = x * x, y2 = y * y, xy = x * y;
  const double r2 = x2 + y2;
  const double radial = 1 + r2 * (K.k1 + r2 * (K.k2 + r2 * K.k3));
  const double xd = x * radial + 2 * K.p1 * xy + K.p2 * (r2 + 2 * x2);
  const double yd = y * radial + K.p1 * (r2 + 2 * y2) + 2 * K.p2 * xy;
  if (J != nullptr) {
    // d(radial)/d(r2)
    const double dradial = K.k1 + r2 * (2 * K.k2 + 3 * K.k3 * r2);
    // d r2/dx = 2x, d r2/dy = 2y
    (*J)(0, 0) = radial + x * dradial * 2 * x + 2 * K.p1 * y + K.p2 * 6 * x;
    (*J)(0, 1) = x * dradial * 2 * y + 2 * K.p1 * x + K.p2 * 2 * y;
    (*J)(1, 0) = y * dradial * 2 * x + K.p1 * 2 * x + 2 * K.p2 * y;
    (*J)(1, 1) = radial + y * dradial * 2 * y + K.p1 * 6 * y + 2 * K.p2 * x;
  }
  return {xd, yd};
}

std::optional<Eigen::Vector2d> undistort_normalized(const CameraIntrinsics& K,
                                                    const Eigen::Vector2d& x_d) {
  if (!x_d.allFinite()) return std::nullopt;
  if (!K.has_distortion()) return x_d;
  Eigen::Vector2d x = x_d;
  Eigen::Matrix2d J;
  Eigen::Vector2d f = distort_normalized(K, x, &J) - x_d;
  double err = f.norm();
  for (int it = 0; it < 50; ++it) {
    if (err < 1e-15 * (1.0 + x_d.norm())) return x;
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) return std::nullopt;
    const Eigen::Vector2d step = J.inverse() * f;
    // Damped: halve the step until the residual decreases.
    double t = 1.0;
    Eigen::Vector2d xn;
    Eigen::Matrix2d Jn;
    Eigen::Vector2d fn;
    double errn = 0;
    for (int k = 0; k < 30; ++k) {
      xn = x - t * step;
      fn = distort_normalized(K, xn, &Jn) - x_d;
      errn = fn.norm();
      if (errn < err || errn < 1e-15) break;
      t *= 0.5;
    }
    if (!(errn < err) && !(errn < 1e-15)) {
      // No progress at machine precision: accept if already tiny.
      return err < 1e-12 ? std::optional<Eigen::Vector2d>(x) : std::nullopt;
    }
    x = xn;
    J = Jn;
    f = fn;
    err = errn;
  }
  return err < 1e-12 ? std::optional<Eigen::Vector2d>(x) : std::nullopt;
}

Eigen::Vector2d project_camera_point(const CameraIntrinsics& K, const Eigen::Vector3d& X,
                                     Eigen::Matrix<double, 2, 3>* jacobian) {
  const double iz = 1.0 / X.z();
  const Eigen::Vector2d xn(X.x() * iz, X.y() * iz);
  Eigen::Matrix2d D;
  const Eigen::Vector2d xd = distort_normalized(K, xn, jacobian ? &D : nullptr);
  if (jacobian != nullptr) {
    Eigen::Matrix<double, 2, 3> dn;
    dn << iz, 0, -xn.x() * iz, 0, iz, -xn.y() * iz;
    Eigen::Matrix2d F = Eigen::Matrix2d::Zero();
    F(0, 0) = K.fx;
    F(1, 1) = K.fy;
    *jacobian = F * D * dn;
  }
  return {K.fx * xd.x() + K.cx, K.fy * xd.y() + K.cy};
}

std::optional<Eigen::Vector3d> pixel_to_camera_ray(const CameraIntrinsics& K,
                                                   const Eigen::Vector2d& uv) {
  const Eigen::Vector2d xd((uv.x() - K.cx) / K.fx, (uv.y() - K.cy) / K.fy);
  auto x = undistort_normalized(K, xd);
  if (!x) return std::nullopt;
  return Eigen::Vector3d(x->x(), x->y(), 1.0);
}

std::optional<Eigen::Vector3d> pixel_to_world_ray(const CameraIntrinsics& K, const Pose& pose,
                                                  const CameraMount& mount,
                                                  const Eigen::Vector2d& uv) {
  auto r = pixel_to_camera_ray(K, uv);
  if (!r) return std::nullopt;
  return (pose.rotation() * mount.R_BC * (*r)).normalized();
}

Result<WorldProjection> project_world_point(const CameraIntrinsics& K, const Pose& pose,
                                            const CameraMount& mount,
                                            const Eigen::Vector3d& X_W,
                                            ProjectionJacobians* jac) {
  const Eigen::Matrix3d R_WB = pose.rotation();
  const Eigen::Vector3d w = X_W - pose.position;
  const Eigen::Vector3d X_B = R_WB.transpose() * w;
  const Eigen::Vector3d a = X_B - mount.t_BC;      // point relative to the optical centre, body
  const Eigen::Matrix3d R_CB = mount.R_BC.transpose();
  WorldProjection out;
  out.point_camera = R_CB * a;
  if (!(out.point_camera.z() > 1e-6)) {
    return OutOfRange("project_world_point: the point is not in front of the camera (depth " +
                      std::to_string(out.point_camera.z()) + " m)");
  }
  Eigen::Matrix<double, 2, 3> Jc;
  out.pixel = project_camera_point(K, out.point_camera, jac ? &Jc : nullptr);
  if (jac != nullptr) {
    const Eigen::Matrix<double, 2, 3> JcRcb = Jc * R_CB;
    const Eigen::Matrix3d R_CW = R_CB * R_WB.transpose();
    jac->d_point = Jc * R_CW;
    // X_B = R_WB^T w. d/dp = -R_WB^T.
    jac->d_pose.leftCols<3>() = -jac->d_point;
    // R_WB = Rz(y) Ry(p) Rx(r).  dR/dy = [e_z]x R; dR/dp = Rz [e_y]x Ry Rx; dR/dr = R [e_x]x.
    // d(R^T w) = (dR)^T w.
    const double r = pose.rpy[0], p = pose.rpy[1], y = pose.rpy[2];
    const Eigen::Matrix3d Rx = rotation_from_rpy({r, 0, 0});
    const Eigen::Matrix3d Ry = rotation_from_rpy({0, p, 0});
    const Eigen::Matrix3d Rz = rotation_from_rpy({0, 0, y});
    const Eigen::Matrix3d dRr = R_WB * skew(Eigen::Vector3d::UnitX());
    const Eigen::Matrix3d dRp = Rz * skew(Eigen::Vector3d::UnitY()) * Ry * Rx;
    const Eigen::Matrix3d dRy = skew(Eigen::Vector3d::UnitZ()) * R_WB;
    jac->d_pose.col(3) = JcRcb * (dRr.transpose() * w);
    jac->d_pose.col(4) = JcRcb * (dRp.transpose() * w);
    jac->d_pose.col(5) = JcRcb * (dRy.transpose() * w);
    // Mount: X_C = R_BC^T Exp(-dtheta) (X_B - t_BC - dt).  d/d dt = -R_CB;
    // Exp(-dtheta) a ~ a - dtheta x a = a + [a]x dtheta  =>  d/d dtheta = R_CB [a]x.
    jac->d_mount.leftCols<3>() = -JcRcb;
    jac->d_mount.rightCols<3>() = JcRcb * skew(a);
  }
  return out;
}

}  // namespace mcdt::geometry
