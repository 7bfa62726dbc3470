// box_to_world node: accuracy and honesty of (z, Q), the bias input, bad input.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include <mcdt/estimation/kalman.hpp>

#include "sim_support.hpp"

namespace mcdt::simtest {
namespace {

struct BoxToWorldTest : ::testing::Test {
  CameraInfo cam = reference_camera();
  PoseWithCovariance pose;
  Eigen::Vector3d P{0.0, 0.0, 0.845};
  BoundingBox tb;
  RegionOfInterest roi;

  void SetUp() override {
    pose.pose = observer_pose(P, 0.4);
    pose.covariance.diagonal() << 0.06, 0.06, 0.01, 1e-5, 1e-5, 1e-5;
    tb = *true_box(cam, pose.pose, P, 1.69);
    // An active ROI around the person: 1.6 x its height, 4:3.
    const double h = 1.6 * tb.height(), w = 4.0 / 3.0 * h;
    roi = {tb.center_u() - w / 2, 0.5 * (tb.top + tb.bottom) - h / 2, w, h, RegionOfInterest::Origin::kTrack};
  }
  NodeRunner open(std::map<std::string, ParamValue> params = {}) {
    NodeRunner r = NodeRunner::create<nodes::BoxToWorldNode>();
    NodeContext ctx;
    ctx.robot_id = 1;
    ctx.node_name = "mav1/project";
    EXPECT_TRUE(r.open(params, ctx).ok());
    r.set_input("pose", pose);
    r.set_input("camera", cam);
    return r;
  }
  Detections detections(std::vector<Box> boxes) const {
    Detections d;
    d.boxes = std::move(boxes);
    d.roi = roi;
    d.image_width = cam.intrinsics.width;
    d.image_height = cam.intrinsics.height;
    return d;
  }
};

TEST_F(BoxToWorldTest, NoiseFreeBoxGivesTheTruthWithinItsCovariance) {
  NodeRunner r = open({{"mean", std::string("point")}});
  r.set_input("pose", pose, Stamp{from_seconds(2.0), 5, 1});  // the pose at the frame's capture time
  r.set_input("detections", detections({to_box(tb)}), Stamp{from_seconds(2.0), 5, 1});
  ASSERT_TRUE(r.process().ok());
  const WorldMeasurements* wm = r.last<WorldMeasurements>("measurements");
  ASSERT_NE(wm, nullptr);
  ASSERT_EQ(wm->measurements.size(), 1u);
  EXPECT_EQ(wm->robot_id, 1u);
  EXPECT_EQ(r.outputs("measurements").back().stamp().capture_time, from_seconds(2.0));
  EXPECT_LT((wm->measurements[0].z - P).norm(), 1e-6);  // the point solution is exact
}

TEST_F(BoxToWorldTest, CovarianceIsHonestOverNoisyBoxes) {
  // Noisy boxes (paper Table I relative to the ROI) AND a reported pose drawn from its
  // covariance: the average NEES of (z - truth) must be near 3 for every mean option.
  for (const char* mean : {"propagated", "point", "debiased"}) {
    NodeRunner r = open({{"mean", std::string(mean)}});
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(0.0, 1.0);
    double nees = 0;
    int n = 0;
    Eigen::Vector3d mean_err = Eigen::Vector3d::Zero();
    for (int i = 0; i < 400; ++i) {
      auto nb = noisy_box(tb, roi, rng, false);
      if (!nb) continue;
      PoseWithCovariance reported = pose;
      for (int k = 0; k < 3; ++k) reported.pose.position[k] += std::sqrt(pose.covariance(k, k)) * g(rng);
      for (int k = 0; k < 3; ++k) reported.pose.rpy[k] += std::sqrt(pose.covariance(3 + k, 3 + k)) * g(rng);
      r.set_input("pose", reported, Stamp{from_seconds(i), std::uint64_t(i), 1});
      r.set_input("detections", detections({to_box(*nb)}), Stamp{from_seconds(i), std::uint64_t(i), 1});
      ASSERT_TRUE(r.process().ok());
      const WorldMeasurements* wm = r.last<WorldMeasurements>("measurements");
      ASSERT_NE(wm, nullptr) << r.last_did_not_run_reason();
      const auto& m = wm->measurements.at(0);
      nees += estimation::mahalanobis_squared<3>(m.z - P, m.covariance);
      mean_err += m.z - P;
      ++n;
    }
    nees /= n;
    mean_err /= n;
    std::printf("[ box_to_world ] mean=%s: %d noisy boxes, average NEES %.3f (3 = honest), mean error (%.3f, %.3f, "
                "%.3f) m\n",
                mean, n, nees, mean_err.x(), mean_err.y(), mean_err.z());
    EXPECT_GT(nees, 2.0) << mean;
    EXPECT_LT(nees, 4.5) << mean;
  }
}

TEST_F(BoxToWorldTest, BiasInputShiftsTheMeasurementByTheOffset) {
  NodeRunner plain = open();
  plain.set_input("detections", detections({to_box(tb)}));
  ASSERT_TRUE(plain.process().ok());
  const auto m0 = plain.last<WorldMeasurements>("measurements")->measurements.at(0);

  NodeRunner biased = open();
  BiasEstimate b;
  b.offset = Eigen::Vector3d(1.5, -0.7, 0.3);
  b.covariance = Eigen::Matrix3d::Identity() * 0.04;
  biased.set_input("bias", b);
  biased.set_input("detections", detections({to_box(tb)}));
  ASSERT_TRUE(biased.process().ok());
  const WorldMeasurements* wm = biased.last<WorldMeasurements>("measurements");
  ASSERT_NE(wm, nullptr);
  const auto& m1 = wm->measurements.at(0);
  EXPECT_LT((m1.z - (m0.z - b.offset)).norm(), 1e-3) << "true = reported - offset";
  EXPECT_NEAR((m1.covariance - m0.covariance).trace(), 3 * 0.04, 0.03) << "offset covariance added";
  EXPECT_LT((wm->robot_pose.pose.position - (pose.pose.position - b.offset)).norm(), 1e-12);
}

TEST_F(BoxToWorldTest, TruncatedEdgeGetsALargeVariance) {
  NodeRunner r = open();
  r.set_input("detections", detections({to_box(tb)}));
  ASSERT_TRUE(r.process().ok());
  const Eigen::Matrix3d Q0 = r.last<WorldMeasurements>("measurements")->measurements.at(0).covariance;
  // The ROI's top at the head: the top edge is truncated.
  NodeRunner t = open();
  Detections d = detections({to_box(tb)});
  d.roi.y = tb.top;
  d.roi.height = roi.y + roi.height - tb.top;
  t.set_input("detections", d);
  ASSERT_TRUE(t.process().ok());
  const Eigen::Matrix3d Q1 = t.last<WorldMeasurements>("measurements")->measurements.at(0).covariance;
  EXPECT_GT(Q1.trace(), 3.0 * Q0.trace());
  EXPECT_GE(t.node<nodes::BoxToWorldNode>().stats().truncated_edges, 1u);
}

TEST_F(BoxToWorldTest, EmptyDetectionsGiveEmptyMeasurements) {
  NodeRunner r = open();
  r.set_input("detections", detections({}));
  ASSERT_TRUE(r.process().ok());
  EXPECT_FALSE(r.last_did_not_run());
  ASSERT_NE(r.last<WorldMeasurements>("measurements"), nullptr);
  EXPECT_TRUE(r.last<WorldMeasurements>("measurements")->measurements.empty());
}

TEST_F(BoxToWorldTest, BadBoxesAreRejectedCountedAndNeverPublished) {
  NodeRunner r = open();
  struct Case {
    Box box;
    const char* category;
    const char* text;
  };
  Box nan = to_box(tb);
  nan.top = std::nan("");
  Box zero = to_box(tb);
  zero.bottom = zero.top;
  Box outside = to_box(tb);
  outside.left = 3000;
  outside.right = 3100;
  Box inf = to_box(tb);
  inf.right = INFINITY;
  const Case cases[] = {{nan, "nan_box", "NaN"},
                        {zero, "zero_size_box", "zero or negative size"},
                        {outside, "box_outside_image", "outside"},
                        {inf, "nan_box", "NaN/inf"}};
  for (const auto& c : cases) {
    r.set_input("detections", detections({c.box}));
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(r.last_did_not_run()) << c.category;
    EXPECT_EQ(r.emitted_last_run("measurements"), 0u) << c.category;
    EXPECT_NE(r.last_did_not_run_reason().find(c.text), std::string::npos) << r.last_did_not_run_reason();
  }
  const auto& s = r.node<nodes::BoxToWorldNode>().stats();
  EXPECT_EQ(s.reasons.at("nan_box"), 2u);
  EXPECT_EQ(s.reasons.at("zero_size_box"), 1u);
  EXPECT_EQ(s.reasons.at("box_outside_image"), 1u);
  EXPECT_EQ(s.boxes_rejected, 4u);
  EXPECT_EQ(s.published, 0u);
  // A good box next to a bad one: only the good one is published.
  r.set_input("detections", detections({nan, to_box(tb)}));
  ASSERT_TRUE(r.process().ok());
  ASSERT_NE(r.last<WorldMeasurements>("measurements"), nullptr);
  EXPECT_EQ(r.last<WorldMeasurements>("measurements")->measurements.size(), 1u);
  EXPECT_TRUE(r.last<WorldMeasurements>("measurements")->measurements[0].z.allFinite());
}

TEST_F(BoxToWorldTest, BadPoseCameraOrBiasRejectTheFrame) {
  // Non-PSD pose covariance.
  {
    NodeRunner r = open();
    PoseWithCovariance bad = pose;
    bad.covariance(0, 0) = -0.5;
    r.set_input("pose", bad);
    r.set_input("detections", detections({to_box(tb)}));
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(r.last_did_not_run());
    EXPECT_EQ(r.emitted_last_run("measurements"), 0u);
    EXPECT_NE(r.last_did_not_run_reason().find("pose covariance"), std::string::npos) << r.last_did_not_run_reason();
    EXPECT_EQ(r.node<nodes::BoxToWorldNode>().stats().reasons.at("bad_pose"), 1u);
  }
  // NaN pose.
  {
    NodeRunner r = open();
    PoseWithCovariance bad = pose;
    bad.pose.rpy.z() = std::nan("");
    r.set_input("pose", bad);
    r.set_input("detections", detections({to_box(tb)}));
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(r.last_did_not_run());
    EXPECT_EQ(r.node<nodes::BoxToWorldNode>().stats().reasons.at("bad_pose"), 1u);
  }
  // Missing camera, missing pose.
  {
    NodeRunner r = NodeRunner::create<nodes::BoxToWorldNode>();
    ASSERT_TRUE(r.open().ok());
    r.set_input("pose", pose);
    r.set_input("detections", detections({to_box(tb)}));
    ASSERT_TRUE(r.process().ok());
    EXPECT_TRUE(r.last_did_not_run());
    EXPECT_NE(r.last_did_not_run_reason().find("camera"), std::string::npos);
    EXPECT_TRUE(r.outputs("measurements").empty());
  }
  {
    // No pose ever received; then a pose far from the frame's capture time.
    NodeRunner r = NodeRunner::create<nodes::BoxToWorldNode>();
    ASSERT_TRUE(r.open().ok());
    r.set_input("camera", cam);
    r.set_input("detections", detections({to_box(tb)}), Stamp{from_seconds(5.0), 1, 1});
    ASSERT_TRUE(r.process().ok());
    EXPECT_NE(r.last_did_not_run_reason().find("self-pose"), std::string::npos);
    r.set_input("pose", pose, Stamp{from_seconds(1.0), 1, 1});
    r.set_input("detections", detections({to_box(tb)}), Stamp{from_seconds(5.0), 2, 1});
    ASSERT_TRUE(r.process().ok());
    EXPECT_NE(r.last_did_not_run_reason().find("capture time"), std::string::npos) << r.last_did_not_run_reason();
    EXPECT_EQ(r.node<nodes::BoxToWorldNode>().stats().frames_rejected, 2u);
    EXPECT_TRUE(r.outputs("measurements").empty());
  }
  // Invalid intrinsics (fx = 0) and a NaN bias.
  {
    NodeRunner r = open();
    CameraInfo bad = cam;
    bad.intrinsics.fx = 0;
    r.set_input("camera", bad);
    r.set_input("detections", detections({to_box(tb)}));
    ASSERT_TRUE(r.process().ok());
    EXPECT_EQ(r.node<nodes::BoxToWorldNode>().stats().reasons.at("bad_camera"), 1u);
    r.set_input("camera", cam);
    BiasEstimate b;
    b.offset.x() = std::nan("");
    r.set_input("bias", b);
    r.set_input("detections", detections({to_box(tb)}));
    ASSERT_TRUE(r.process().ok());
    EXPECT_EQ(r.node<nodes::BoxToWorldNode>().stats().reasons.at("bad_bias"), 1u);
    EXPECT_TRUE(r.outputs("measurements").empty());
  }
}

}  // namespace
}  // namespace mcdt::simtest
