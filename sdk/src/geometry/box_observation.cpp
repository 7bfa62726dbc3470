#include "mcdt/geometry/box_observation.hpp"

#include <cmath>
#include "mcdt/geometry/pinhole.hpp"

namespace mcdt::geometry {

Eigen::Vector3d BoxObservation::measured() const {
  return {box.top, box.bottom, 0.5 * (box.left + box.right)};
}


Result<BoxPrediction> predict_box(const BoxObservation& obs, const Eigen::Vector3d& centroid,
                                  const BoxPredictionOptions& options) {
  const EdgeVariances& ev = obs.edge_variances;
  if (!centroid.allFinite()) return InvalidArgument("predict_box: the centroid has a NaN/inf entry");
  if (!(ev.top >= 0) || !(ev.bottom >= 0) || !(ev.left >= 0) || !(ev.right >= 0) ||
      !std::isfinite(ev.top + ev.bottom + ev.left + ev.right)) {
    return InvalidArgument("predict_box: edge variances must be finite and >= 0");
  }
  if (options.centroid_covariance && !(options.centroid_covariance->allFinite() &&
                                       (options.centroid_covariance->diagonal().array() >= 0).all())) {
    return InvalidArgument("predict_box: the centroid covariance has a NaN/inf or negative diagonal entry");
  }
  BoxPrediction out;
  out.measured = obs.measured();
  if (!out.measured.allFinite()) return InvalidArgument("predict_box: the box has a NaN/inf edge");
  const double half = 0.5 * obs.height.mean;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Pose& at = obs.linearization_pose ? *obs.linearization_pose : obs.pose.pose;
  if (!at.position.allFinite() || !at.rpy.allFinite()) {
    return InvalidArgument("predict_box: the linearization pose has a NaN/inf entry");
  }
  ProjectionJacobians jh, jf, jc;
  auto head = project_world_point(obs.intrinsics, at, obs.mount, centroid + half * up, &jh);
  if (!head) return head.status().with_context("predict_box: head");
  auto feet = project_world_point(obs.intrinsics, at, obs.mount, centroid - half * up, &jf);
  if (!feet) return feet.status().with_context("predict_box: feet");
  auto centre = project_world_point(obs.intrinsics, at, obs.mount, centroid, &jc);
  if (!centre) return centre.status().with_context("predict_box: centre");
  out.predicted = {head->pixel.y(), feet->pixel.y(), centre->pixel.x()};
  out.depth = centre->point_camera.z();
  if (obs.linearization_pose) {
    auto h = project_world_point(obs.intrinsics, obs.pose.pose, obs.mount, centroid + half * up);
    auto f = project_world_point(obs.intrinsics, obs.pose.pose, obs.mount, centroid - half * up);
    auto c = project_world_point(obs.intrinsics, obs.pose.pose, obs.mount, centroid);
    if (!h || !f || !c) return OutOfRange("predict_box: the person is not in front of the camera");
    out.predicted = {h->pixel.y(), f->pixel.y(), c->pixel.x()};
    out.depth = c->point_camera.z();
  }
  out.d_centroid.row(0) = jh.d_point.row(1);
  out.d_centroid.row(1) = jf.d_point.row(1);
  out.d_centroid.row(2) = jc.d_point.row(0);

  Matrix6d pose_cov = obs.pose.covariance;
  if (options.pose_noise == PoseNoise::kWithoutAppliedOffset) {
    pose_cov.topLeftCorner<3, 3>() -= obs.applied_offset_covariance;
  }
  Eigen::Matrix<double, 3, 6> d_pose, d_mount;
  d_pose.row(0) = jh.d_pose.row(1);
  d_pose.row(1) = jf.d_pose.row(1);
  d_pose.row(2) = jc.d_pose.row(0);
  d_mount.row(0) = jh.d_mount.row(1);
  d_mount.row(1) = jf.d_mount.row(1);
  d_mount.row(2) = jc.d_mount.row(0);
  // d(top)/dH = +1/2 dv_head/dz, d(bottom)/dH = -1/2 dv_feet/dz; the centre does not move.
  const Eigen::Vector3d j_height(0.5 * jh.d_point(1, 2), -0.5 * jf.d_point(1, 2), 0.0);
  Eigen::Matrix3d R = Eigen::Vector3d(ev.top, ev.bottom, 0.25 * (ev.left + ev.right)).asDiagonal();
  R += d_pose * pose_cov * d_pose.transpose();
  if (obs.mount.covariance) R += d_mount * (*obs.mount.covariance) * d_mount.transpose();
  R += (obs.height.stddev * obs.height.stddev) * j_height * j_height.transpose();
  if (options.centroid_covariance) {
    R += out.d_centroid * (*options.centroid_covariance) * out.d_centroid.transpose();
  }
  out.noise = 0.5 * (R + R.transpose());
  if (!out.noise.allFinite()) return InvalidArgument("predict_box: the noise has a NaN/inf entry");
  return out;
}

}  // namespace mcdt::geometry
