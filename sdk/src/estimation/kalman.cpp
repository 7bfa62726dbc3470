#include "mcdt/estimation/kalman.hpp"

namespace mcdt::estimation {

Result<UpdateReport<3>> update_position(PersonState& s, const Eigen::Vector3d& z,
                                        const Eigen::Matrix3d& R, const ChiSquareGate* gate) {
  if (!z.allFinite() || !R.allFinite()) {
    return InvalidArgument("update_position: z or R has a NaN/inf entry");
  }
  UpdateReport<3> rep;
  const Matrix6d& P = s.covariance;
  rep.innovation = z - s.mean.head<3>();
  const Eigen::Matrix<double, 6, 3> PHt = P.leftCols<3>();  // P H^T, H = [I 0]
  rep.S = P.topLeftCorner<3, 3>() + R;
  Eigen::LLT<Eigen::Matrix3d> llt(rep.S);
  if (llt.info() != Eigen::Success) {
    return InvalidArgument(
        "update_position: innovation covariance P_pp + R is not positive definite; check "
        "that R is a PSD covariance in m^2");
  }
  rep.nis = rep.innovation.dot(llt.solve(rep.innovation));
  if (gate != nullptr && !gate->accepts(rep.nis)) {
    rep.accepted = false;
    return rep;
  }
  const Eigen::Matrix<double, 6, 3> K = llt.solve(PHt.transpose()).transpose();
  s.mean += K * rep.innovation;
  // Joseph: A P A^T + K R K^T with A = I - K H = I - [K 0].
  Matrix6d A = Matrix6d::Identity();
  A.leftCols<3>() -= K;
  const Matrix6d Pn = A * P * A.transpose() + K * R * K.transpose();
  s.covariance = 0.5 * (Pn + Pn.transpose());
  return rep;
}

}  // namespace mcdt::estimation
