#include "wire_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <mcdt/estimation/covariance.hpp>

namespace mcdt::transport::dds {

namespace {

template <int R, int C>
using RowMajor = Eigen::Matrix<double, R, C, (C == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;

template <int R, int C>
Eigen::Matrix<double, R, C> from_row_major(const double* a) {
  return Eigen::Map<const RowMajor<R, C>>(a);
}
template <int R, int C>
void to_row_major(const Eigen::Matrix<double, R, C>& m, double* a) {
  Eigen::Map<RowMajor<R, C>> out(a);
  out = m;
}

bool all_finite(const double* a, std::size_t n) {
  return std::all_of(a, a + n, [](double x) { return std::isfinite(x); });
}

Rejection malformed(std::string detail) { return {RejectReason::kMalformed, std::move(detail)}; }

/// The sender and the stamp, common to every sample type.
constexpr std::size_t kMaxTeamName = 256;

bool within(std::int64_t t, const WireLimits& limits) {
  if (limits.max_time_difference_ns <= 0) return true;
  // |t - now| <= max, written so that no hostile t overflows
  return t >= limits.now_unix_ns - limits.max_time_difference_ns && t <= limits.now_unix_ns + limits.max_time_difference_ns;
}

std::optional<Rejection> check_header(std::uint16_t version, std::uint32_t sender, const char* team,
                                      const mcdt_wire_Stamp& stamp, std::int64_t publish_time, const WireLimits& limits) {
  if (version != mcdt_wire_FORMAT_VERSION)
    return Rejection{RejectReason::kWrongVersion, "format version " + std::to_string(version) + ", expected " +
                                                       std::to_string(mcdt_wire_FORMAT_VERSION)};
  if (team == nullptr || std::strlen(team) > kMaxTeamName) return malformed("team name missing or too long");
  if (limits.team != team)
    return Rejection{RejectReason::kOtherTeam, "team '" + std::string(team) + "', not '" + limits.team + "'"};
  const auto& known = limits.known_robot_ids;
  if (sender == 0 || sender == limits.own_robot_id ||
      (!known.empty() && std::find(known.begin(), known.end(), sender) == known.end()))
    return Rejection{RejectReason::kUnknownRobot, "sender robot " + std::to_string(sender) + " is not a teammate"};
  if (stamp.robot_id != sender)
    return malformed("stamp robot " + std::to_string(stamp.robot_id) + " differs from sender " + std::to_string(sender));
  if (stamp.capture_time_unix_ns <= 0) return malformed("capture time is not a positive UNIX time");
  if (!within(stamp.capture_time_unix_ns, limits) || !within(publish_time, limits))
    return malformed("capture or publish time more than " + std::to_string(limits.max_time_difference_ns / kNsPerSecond) +
                     " s from our clock");
  return std::nullopt;
}

std::optional<Rejection> decode_pose6(const mcdt_wire_Pose6& w, geometry::Pose& out, const std::string& what) {
  if (!all_finite(w.position, 3) || !all_finite(w.rpy, 3)) return malformed(what + ": not finite");
  out.position = from_row_major<3, 1>(w.position);
  out.rpy = from_row_major<3, 1>(w.rpy);
  return std::nullopt;
}

std::optional<Rejection> decode_pose_cov(const mcdt_wire_PoseCov& w, PoseWithCovariance& out, const std::string& what) {
  if (auto r = decode_pose6(w.pose, out.pose, what)) return r;
  out.covariance = from_row_major<6, 6>(w.covariance);
  if (Status st = estimation::check_covariance(out.covariance, what + " covariance"); !st.ok())
    return malformed(st.message());
  return std::nullopt;
}

std::optional<Rejection> decode_box(const mcdt_wire_BoxObservation& w, geometry::BoxObservation& out) {
  if (!all_finite(w.box, 4) || !all_finite(w.edge_variances, 4) || !all_finite(w.intrinsics, 9) ||
      !all_finite(w.height_prior, 2))
    return malformed("box: not finite");
  out.box = {w.box[0], w.box[1], w.box[2], w.box[3]};
  if (out.box.height() <= 0 || out.box.width() < 0) return malformed("box: bottom above top or right of left");
  if (*std::min_element(w.edge_variances, w.edge_variances + 4) < 0) return malformed("box: negative edge variance");
  out.edge_variances = {w.edge_variances[0], w.edge_variances[1], w.edge_variances[2], w.edge_variances[3],
                        (w.truncated & 1) != 0, (w.truncated & 2) != 0, (w.truncated & 4) != 0,
                        (w.truncated & 8) != 0};
  auto& k = out.intrinsics;
  k.width = w.image_size[0], k.height = w.image_size[1];
  k.fx = w.intrinsics[0], k.fy = w.intrinsics[1], k.cx = w.intrinsics[2], k.cy = w.intrinsics[3];
  k.k1 = w.intrinsics[4], k.k2 = w.intrinsics[5], k.p1 = w.intrinsics[6], k.p2 = w.intrinsics[7], k.k3 = w.intrinsics[8];
  if (Status st = k.validate(); !st.ok()) return malformed("box intrinsics: " + st.message());
  out.mount.R_BC = from_row_major<3, 3>(w.mount_rotation);
  out.mount.t_BC = from_row_major<3, 1>(w.mount_offset);
  out.mount.covariance.reset();
  if (w.mount_covariance._length == 36)
    out.mount.covariance = from_row_major<6, 6>(w.mount_covariance._buffer);
  else if (w.mount_covariance._length != 0)
    return malformed("box mount covariance has " + std::to_string(w.mount_covariance._length) + " entries, not 0 or 36");
  if (Status st = out.mount.validate(); !st.ok()) return malformed("box mount: " + st.message());
  if (auto r = decode_pose_cov(w.pose, out.pose, "box pose")) return r;
  out.height = {w.height_prior[0], w.height_prior[1]};
  if (out.height.mean <= 0 || out.height.stddev < 0) return malformed("box height prior out of range");
  out.linearization_pose.reset();
  if (w.linearization_pose._length == 1) {
    geometry::Pose lin;
    if (auto r = decode_pose6(w.linearization_pose._buffer[0], lin, "box linearization pose")) return r;
    out.linearization_pose = lin;
  }
  out.applied_offset_covariance = from_row_major<3, 3>(w.applied_offset_covariance);
  if (Status st = estimation::check_covariance(out.applied_offset_covariance, "box applied offset covariance"); !st.ok())
    return malformed(st.message());
  return std::nullopt;
}

std::optional<Rejection> decode_measurement(const mcdt_wire_WorldMeasurement& w, WorldMeasurement& out) {
  if (!all_finite(w.z, 3) || !std::isfinite(w.score)) return malformed("z or score not finite");
  out.z = from_row_major<3, 1>(w.z);
  out.covariance = from_row_major<3, 3>(w.covariance);
  out.score = w.score;
  if (Status st = estimation::check_covariance(out.covariance, "covariance"); !st.ok()) return malformed(st.message());
  out.box.reset();
  if (w.box._length > 1) return malformed("more than one box");
  if (w.box._length == 1) {
    if (w.box._buffer == nullptr) return malformed("box sequence without buffer");
    geometry::BoxObservation box;
    if (auto r = decode_box(w.box._buffer[0], box)) return r;
    out.box = std::move(box);
  }
  return std::nullopt;
}

Stamp to_stamp(const mcdt_wire_Stamp& s) { return Stamp{s.capture_time_unix_ns, s.sequence_number, s.robot_id}; }

mcdt_wire_Stamp from_stamp(const Stamp& s) { return mcdt_wire_Stamp{s.capture_time, s.sequence, s.robot_id}; }

mcdt_wire_Pose6 encode_pose6(const geometry::Pose& p) {
  mcdt_wire_Pose6 w{};
  to_row_major<3, 1>(p.position, w.position);
  to_row_major<3, 1>(p.rpy, w.rpy);
  return w;
}

mcdt_wire_PoseCov encode_pose_cov(const PoseWithCovariance& p) {
  mcdt_wire_PoseCov w{};
  w.pose = encode_pose6(p.pose);
  to_row_major<6, 6>(p.covariance, w.covariance);
  return w;
}

/// Fills `w` from `b`; `mount_cov` and `lin` are where its sequences point.
void encode_box(const geometry::BoxObservation& b, mcdt_wire_BoxObservation& w, std::vector<double>& mount_cov,
                mcdt_wire_Pose6& lin) {
  w = mcdt_wire_BoxObservation{};
  const double box[4] = {b.box.top, b.box.bottom, b.box.left, b.box.right};
  std::copy(box, box + 4, w.box);
  const auto& e = b.edge_variances;
  const double ev[4] = {e.top, e.bottom, e.left, e.right};
  std::copy(ev, ev + 4, w.edge_variances);
  w.truncated = static_cast<std::uint8_t>((e.top_truncated ? 1 : 0) | (e.bottom_truncated ? 2 : 0) |
                                          (e.left_truncated ? 4 : 0) | (e.right_truncated ? 8 : 0));
  const auto& k = b.intrinsics;
  w.image_size[0] = k.width, w.image_size[1] = k.height;
  const double in[9] = {k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3};
  std::copy(in, in + 9, w.intrinsics);
  to_row_major<3, 3>(b.mount.R_BC, w.mount_rotation);
  to_row_major<3, 1>(b.mount.t_BC, w.mount_offset);
  mount_cov.assign(b.mount.covariance ? 36 : 0, 0.0);
  if (b.mount.covariance) to_row_major<6, 6>(*b.mount.covariance, mount_cov.data());
  w.mount_covariance = dds_sequence_double{static_cast<std::uint32_t>(mount_cov.size()),
                                           static_cast<std::uint32_t>(mount_cov.size()), mount_cov.data(), false};
  w.pose = encode_pose_cov(b.pose);
  w.height_prior[0] = b.height.mean, w.height_prior[1] = b.height.stddev;
  if (b.linearization_pose) lin = encode_pose6(*b.linearization_pose);
  const std::uint32_t n_lin = b.linearization_pose ? 1 : 0;
  w.linearization_pose = dds_sequence_mcdt_wire_Pose6{n_lin, n_lin, n_lin ? &lin : nullptr, false};
  to_row_major<3, 3>(b.applied_offset_covariance, w.applied_offset_covariance);
}

}  // namespace

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::kMalformed: return "malformed";
    case RejectReason::kWrongVersion: return "wrong_version";
    case RejectReason::kUnknownRobot: return "unknown_robot";
    case RejectReason::kOversized: return "oversized";
    case RejectReason::kOtherTeam: return "other_team";
    case RejectReason::kCount: break;
  }
  return "?";
}

DecodeResult<WorldMeasurements> decode_measurements(const mcdt_wire_WorldMeasurements& s, const WireLimits& limits) {
  if (auto r = check_header(s.version, s.sender_id, s.team, s.stamp, s.publish_time_unix_ns, limits)) return *r;
  const auto n = s.measurements._length;
  if (n > limits.max_measurements)
    return Rejection{RejectReason::kOversized, std::to_string(n) + " measurements, at most " +
                                                   std::to_string(limits.max_measurements) + " accepted"};
  if (n > 0 && s.measurements._buffer == nullptr) return malformed("measurement sequence without buffer");
  Decoded<WorldMeasurements> out;
  out.message.robot_id = s.sender_id;
  if (auto r = decode_pose_cov(s.robot_pose, out.message.robot_pose, "robot pose")) return *r;
  out.message.measurements.resize(n);
  for (std::uint32_t i = 0; i < n; ++i)
    if (auto r = decode_measurement(s.measurements._buffer[i], out.message.measurements[i]))
      return Rejection{r->reason, "measurement " + std::to_string(i) + ": " + r->detail};
  out.stamp = to_stamp(s.stamp);
  out.publish_time_unix_ns = s.publish_time_unix_ns;
  return out;
}

DecodeResult<PoseWithCovariance> decode_pose(const mcdt_wire_PoseSample& s, const WireLimits& limits) {
  if (auto r = check_header(s.version, s.sender_id, s.team, s.stamp, s.publish_time_unix_ns, limits)) return *r;
  Decoded<PoseWithCovariance> out;
  if (auto r = decode_pose_cov(s.pose, out.message, "pose")) return *r;
  out.stamp = to_stamp(s.stamp);
  out.publish_time_unix_ns = s.publish_time_unix_ns;
  return out;
}

std::unique_ptr<EncodedMeasurements> encode_measurements(const WorldMeasurements& m, const Stamp& stamp,
                                                         std::int64_t publish_time_unix_ns, const std::string& team) {
  auto e = std::make_unique<EncodedMeasurements>();
  e->team = team;
  const std::size_t n = m.measurements.size();
  e->items.resize(n);
  e->boxes.resize(n);
  e->mount_covariances.resize(n);
  e->linearization_poses.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const WorldMeasurement& x = m.measurements[i];
    mcdt_wire_WorldMeasurement& w = e->items[i];
    to_row_major<3, 1>(x.z, w.z);
    to_row_major<3, 3>(x.covariance, w.covariance);
    w.score = x.score;
    if (x.box) encode_box(*x.box, e->boxes[i], e->mount_covariances[i], e->linearization_poses[i]);
    const std::uint32_t nb = x.box ? 1 : 0;
    w.box = dds_sequence_mcdt_wire_BoxObservation{nb, nb, nb ? &e->boxes[i] : nullptr, false};
  }
  auto& s = e->sample;
  s.version = mcdt_wire_FORMAT_VERSION;
  s.sender_id = stamp.robot_id;
  s.team = e->team.data();
  s.stamp = from_stamp(stamp);
  s.publish_time_unix_ns = publish_time_unix_ns;
  s.robot_pose = encode_pose_cov(m.robot_pose);
  s.measurements = dds_sequence_mcdt_wire_WorldMeasurement{static_cast<std::uint32_t>(n),
                                                           static_cast<std::uint32_t>(n),
                                                           n ? e->items.data() : nullptr, false};
  return e;
}

mcdt_wire_PoseSample encode_pose(const PoseWithCovariance& p, const Stamp& stamp, std::int64_t publish_time_unix_ns,
                                 const std::string& team) {
  mcdt_wire_PoseSample s{};
  s.version = mcdt_wire_FORMAT_VERSION;
  s.sender_id = stamp.robot_id;
  s.team = const_cast<char*>(team.c_str());  // the C type is not const; the writer only reads it
  s.stamp = from_stamp(stamp);
  s.publish_time_unix_ns = publish_time_unix_ns;
  s.pose = encode_pose_cov(p);
  return s;
}

}  // namespace mcdt::transport::dds
