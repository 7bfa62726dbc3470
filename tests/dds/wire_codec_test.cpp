// The decoders of samples from outside: every field round-trips, every bad sample is
// rejected with the right reason (wire_codec.hpp).

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "wire_codec.hpp"

namespace mcdt::transport::dds {
namespace {

constexpr std::int64_t kUnixNs = 1'700'000'000'000'000'000;

geometry::BoxObservation sample_box() {
  geometry::BoxObservation b;
  b.box = {400, 520, 600, 640};
  b.edge_variances = {9, 16, 4, 25, true, false, false, true};
  b.intrinsics = geometry::CameraIntrinsics::reference_simulated();
  b.intrinsics.k1 = 0.01;
  b.mount = geometry::CameraMount::reference();
  geometry::Matrix6d mc = geometry::Matrix6d::Identity() * 1e-4;
  b.mount.covariance = mc;
  b.pose.pose.position = {1, 2, 8};
  b.pose.pose.rpy = {0.01, -0.02, 1.5};
  b.pose.covariance = geometry::Matrix6d::Identity() * 0.05;
  b.height = {1.7, 0.12};
  b.linearization_pose = geometry::Pose{{1.1, 2.1, 8.0}, {0, 0, 1.4}};
  b.applied_offset_covariance = Eigen::Matrix3d::Identity() * 0.2;
  return b;
}

WorldMeasurements sample_measurements() {
  WorldMeasurements m;
  m.robot_id = 2;
  m.robot_pose.pose.position = {3, -4, 8};
  m.robot_pose.pose.rpy = {0, 0.1, -2};
  m.robot_pose.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-4, 1e-4, 1e-4;
  WorldMeasurement a;
  a.z = {0.5, 1.5, 0.85};
  a.covariance << 0.5, 0.1, 0, 0.1, 0.4, 0, 0, 0, 0.2;
  a.score = 0.9f;
  a.box = sample_box();
  WorldMeasurement b;  // no box attached
  b.z = {-1, 2, 0.8};
  b.score = 0.4f;
  m.measurements = {a, b};
  return m;
}

const Stamp kStamp{kUnixNs, 42, 2};
const std::string kTeam = "red";
WireLimits teammates_of_1() { return WireLimits{kTeam, 1, {2, 3}, 32}; }

Rejection rejected(const DecodeResult<WorldMeasurements>& r) {
  EXPECT_TRUE(std::holds_alternative<Rejection>(r)) << "accepted";
  return std::holds_alternative<Rejection>(r) ? std::get<Rejection>(r) : Rejection{RejectReason::kCount, ""};
}

TEST(WireCodec, MeasurementsRoundTripEveryField) {
  const WorldMeasurements m = sample_measurements();
  auto e = encode_measurements(m, kStamp, kUnixNs + 5, kTeam);
  auto r = decode_measurements(e->sample, teammates_of_1());
  ASSERT_TRUE(std::holds_alternative<Decoded<WorldMeasurements>>(r)) << std::get<Rejection>(r).detail;
  const auto& d = std::get<Decoded<WorldMeasurements>>(r);
  EXPECT_EQ(d.stamp, kStamp);
  EXPECT_EQ(d.publish_time_unix_ns, kUnixNs + 5);
  EXPECT_EQ(d.message.robot_id, 2u);
  EXPECT_EQ(d.message.robot_pose.pose.position, m.robot_pose.pose.position);
  EXPECT_EQ(d.message.robot_pose.covariance, m.robot_pose.covariance);
  ASSERT_EQ(d.message.measurements.size(), 2u);
  const auto& a = d.message.measurements[0];
  EXPECT_EQ(a.z, m.measurements[0].z);
  EXPECT_EQ(a.covariance, m.measurements[0].covariance);  // row-major both ways: not transposed
  EXPECT_EQ(a.score, 0.9f);
  ASSERT_TRUE(a.box.has_value());
  const auto& box = *a.box, &want = *m.measurements[0].box;
  EXPECT_EQ(box.box.bottom, want.box.bottom);
  EXPECT_EQ(box.box.left, want.box.left);
  EXPECT_EQ(box.edge_variances.right, 25);
  EXPECT_TRUE(box.edge_variances.top_truncated);
  EXPECT_FALSE(box.edge_variances.bottom_truncated);
  EXPECT_TRUE(box.edge_variances.right_truncated);
  EXPECT_EQ(box.intrinsics.width, want.intrinsics.width);
  EXPECT_EQ(box.intrinsics.k1, 0.01);
  EXPECT_EQ(box.mount.R_BC, want.mount.R_BC);
  EXPECT_EQ(box.mount.t_BC, want.mount.t_BC);
  ASSERT_TRUE(box.mount.covariance.has_value());
  EXPECT_EQ(*box.mount.covariance, *want.mount.covariance);
  EXPECT_EQ(box.pose.pose.rpy, want.pose.pose.rpy);
  EXPECT_EQ(box.height.stddev, 0.12);
  ASSERT_TRUE(box.linearization_pose.has_value());
  EXPECT_EQ(box.linearization_pose->position, want.linearization_pose->position);
  EXPECT_EQ(box.applied_offset_covariance, want.applied_offset_covariance);
  EXPECT_FALSE(d.message.measurements[1].box.has_value());
}

TEST(WireCodec, PoseRoundTrips) {
  PoseWithCovariance p;
  p.pose.position = {1, 2, 3};
  p.pose.rpy = {0.1, 0.2, 0.3};
  p.covariance(0, 1) = p.covariance(1, 0) = 0.01;
  p.covariance.diagonal().setConstant(0.1);
  auto r = decode_pose(encode_pose(p, kStamp, kUnixNs, kTeam), teammates_of_1());
  ASSERT_TRUE(std::holds_alternative<Decoded<PoseWithCovariance>>(r));
  EXPECT_EQ(std::get<Decoded<PoseWithCovariance>>(r).message.covariance, p.covariance);
  EXPECT_EQ(std::get<Decoded<PoseWithCovariance>>(r).stamp, kStamp);
}

TEST(WireCodec, RejectsWrongVersion) {
  auto e = encode_measurements(sample_measurements(), kStamp, kUnixNs, kTeam);
  e->sample.version = mcdt_wire_FORMAT_VERSION + 1;
  EXPECT_EQ(rejected(decode_measurements(e->sample, teammates_of_1())).reason, RejectReason::kWrongVersion);
}

TEST(WireCodec, RejectsUnknownOwnAndZeroRobotIds) {
  for (std::uint32_t id : {7u, 1u, 0u}) {  // not a teammate, ourselves, nobody
    auto e = encode_measurements(sample_measurements(), Stamp{kUnixNs, 1, id}, kUnixNs, kTeam);
    EXPECT_EQ(rejected(decode_measurements(e->sample, teammates_of_1())).reason, RejectReason::kUnknownRobot) << id;
  }
  // An empty teammate list accepts any other id.
  auto e = encode_measurements(sample_measurements(), Stamp{kUnixNs, 1, 7}, kUnixNs, kTeam);
  EXPECT_TRUE(std::holds_alternative<Decoded<WorldMeasurements>>(decode_measurements(e->sample, WireLimits{kTeam, 1, {}, 32})));
}

TEST(WireCodec, RejectsAnotherTeamsSamples) {
  // A writer in partition "*" reaches every team: the team in the sample is checked too.
  auto e = encode_measurements(sample_measurements(), kStamp, kUnixNs, "blue");
  const Rejection r = rejected(decode_measurements(e->sample, teammates_of_1()));
  EXPECT_EQ(r.reason, RejectReason::kOtherTeam);
  EXPECT_NE(r.detail.find("'blue'"), std::string::npos) << r.detail;
  auto m = encode_measurements(sample_measurements(), kStamp, kUnixNs, kTeam);
  m->sample.team = nullptr;
  EXPECT_EQ(rejected(decode_measurements(m->sample, teammates_of_1())).reason, RejectReason::kMalformed);
}

TEST(WireCodec, RejectsOversized) {
  WorldMeasurements m = sample_measurements();
  m.measurements.resize(33, m.measurements[1]);
  auto e = encode_measurements(m, kStamp, kUnixNs, kTeam);
  EXPECT_EQ(rejected(decode_measurements(e->sample, teammates_of_1())).reason, RejectReason::kOversized);
}

TEST(WireCodec, RejectsMalformedSamples) {
  struct Case {
    const char* what;
    void (*spoil)(EncodedMeasurements&);
  };
  const Case cases[] = {
      {"stamp robot differs from sender", [](EncodedMeasurements& e) { e.sample.stamp.robot_id = 3; }},
      {"capture time not positive", [](EncodedMeasurements& e) { e.sample.stamp.capture_time_unix_ns = -5; }},
      {"NaN z", [](EncodedMeasurements& e) { e.items[1].z[0] = std::numeric_limits<double>::quiet_NaN(); }},
      {"inf score", [](EncodedMeasurements& e) { e.items[1].score = std::numeric_limits<float>::infinity(); }},
      {"asymmetric covariance", [](EncodedMeasurements& e) { e.items[0].covariance[1] = 0.3; }},
      {"negative variance", [](EncodedMeasurements& e) { e.items[1].covariance[4] = -1; }},
      {"robot pose not PSD", [](EncodedMeasurements& e) { e.sample.robot_pose.covariance[0] = -0.1; }},
      {"box upside down", [](EncodedMeasurements& e) { e.boxes[0].box[1] = 300; }},
      {"box edge variance negative", [](EncodedMeasurements& e) { e.boxes[0].edge_variances[2] = -1; }},
      {"box intrinsics zero focal", [](EncodedMeasurements& e) { e.boxes[0].intrinsics[0] = 0; }},
      {"box mount not a rotation", [](EncodedMeasurements& e) { e.boxes[0].mount_rotation[0] = 2; }},
      {"box mount covariance of 5", [](EncodedMeasurements& e) { e.boxes[0].mount_covariance._length = 5; }},
      {"box height prior negative", [](EncodedMeasurements& e) { e.boxes[0].height_prior[0] = -1.7; }},
      {"sequence without buffer", [](EncodedMeasurements& e) { e.sample.measurements._buffer = nullptr; }},
  };
  for (const Case& c : cases) {
    auto e = encode_measurements(sample_measurements(), kStamp, kUnixNs, kTeam);
    c.spoil(*e);
    const Rejection r = rejected(decode_measurements(e->sample, teammates_of_1()));
    EXPECT_EQ(r.reason, RejectReason::kMalformed) << c.what;
    EXPECT_FALSE(r.detail.empty()) << c.what;
  }
}

TEST(WireCodec, RejectsStampsFarFromOurClock) {
  WireLimits limits = teammates_of_1();
  limits.max_time_difference_ns = 60 * kNsPerSecond;
  limits.now_unix_ns = kUnixNs;
  auto at = [&](std::int64_t capture, std::int64_t publish) {
    auto e = encode_measurements(sample_measurements(), Stamp{capture, 1, 2}, publish, kTeam);
    return decode_measurements(e->sample, limits);
  };
  EXPECT_TRUE(std::holds_alternative<Decoded<WorldMeasurements>>(at(kUnixNs - 59 * kNsPerSecond, kUnixNs)));
  EXPECT_EQ(rejected(at(kUnixNs + 61 * kNsPerSecond, kUnixNs)).reason, RejectReason::kMalformed);
  EXPECT_EQ(rejected(at(kUnixNs, std::numeric_limits<std::int64_t>::min())).reason, RejectReason::kMalformed);
  EXPECT_EQ(rejected(at(std::numeric_limits<std::int64_t>::max(), kUnixNs)).reason, RejectReason::kMalformed);
}

TEST(WireCodec, RejectsMalformedPose) {
  PoseWithCovariance p;
  auto s = encode_pose(p, kStamp, kUnixNs, kTeam);
  s.pose.pose.rpy[2] = std::numeric_limits<double>::infinity();
  auto r = decode_pose(s, teammates_of_1());
  ASSERT_TRUE(std::holds_alternative<Rejection>(r));
  EXPECT_EQ(std::get<Rejection>(r).reason, RejectReason::kMalformed);
}

}  // namespace
}  // namespace mcdt::transport::dds
