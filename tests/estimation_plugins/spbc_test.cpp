// Self-pose bias correction: the PoseBiasFilter math and the closed loop with two robots.
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <mcdt/estimation/pose_bias.hpp>

#include "sim_support.hpp"

namespace mcdt::simtest {
namespace {

using estimation::PoseBiasFilter;
using estimation::PoseBiasParams;

TEST(PoseBiasFilter, DecaysToTenPercentInThirtySecondsAndGainsVariance) {
  PoseBiasFilter f;
  f.reset(0.0);
  EXPECT_EQ(f.covariance().diagonal(), Eigen::Vector3d(1, 1, 3));
  // Observe a 1 m x offset very precisely, then let it decay for 30 s.
  auto r = f.update(Eigen::Vector3d(1, 0, 0), Eigen::Matrix3d::Identity() * 1e-8, Eigen::Vector3d::Zero(),
                    Eigen::Matrix3d::Zero());
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(f.offset().x(), 1.0, 1e-6);
  const double P0 = f.covariance()(0, 0);
  ASSERT_TRUE(f.predict(30.0).ok());
  EXPECT_NEAR(f.offset().x(), 0.1, 1e-7);
  // P = b^2 P0 + q (1 - b^2) / (2 lambda), b = 0.1.
  const double lambda = std::log(10.0) / 30.0;
  EXPECT_NEAR(f.covariance()(0, 0), 0.01 * P0 + 0.02 * (1 - 0.01) / (2 * lambda), 1e-12);
  // Small steps give q dt to first order.
  PoseBiasFilter g;
  g.reset(0.0);
  ASSERT_TRUE(g.predict(1e-3).ok());
  EXPECT_NEAR(g.covariance()(1, 1), std::exp(-2 * lambda * 1e-3) * 1.0 + 0.02e-3, 1e-8);
}

TEST(PoseBiasFilter, SignConventionAndAppliedOffset) {
  // Reported = true + o: a measurement from the reported pose is displaced by +o.
  const Eigen::Vector3d o(2.0, -1.0, 0.5), p(10, 5, 0.85);
  PoseBiasParams prm;
  prm.initial_variance = Eigen::Vector3d(1e6, 1e6, 1e6);
  PoseBiasFilter raw(prm);
  raw.reset(0);
  ASSERT_TRUE(raw.update(p + o, Eigen::Matrix3d::Identity() * 1e-6, p, Eigen::Matrix3d::Zero()).ok());
  EXPECT_LT((raw.offset() - o).norm(), 1e-6);
  // Same information from a measurement already corrected by 1.5 m of the offset.
  PoseBiasFilter corr(prm);
  corr.reset(0);
  const Eigen::Vector3d applied(1.5, 0, 0);
  ASSERT_TRUE(corr.update(p + o - applied, Eigen::Matrix3d::Identity() * 1e-6, p, Eigen::Matrix3d::Zero(), applied)
                  .ok());
  EXPECT_LT((corr.offset() - o).norm(), 1e-6);
}

TEST(PoseBiasFilter, RejectsBadInputAndGates) {
  PoseBiasFilter f;
  f.reset(0);
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(0, 0) = -1;
  EXPECT_FALSE(f.update(Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
                        Eigen::Matrix3d::Zero())
                   .ok());
  EXPECT_FALSE(f.update(Eigen::Vector3d::Zero(), bad, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()).ok());
  EXPECT_EQ(f.updates(), 0u);
  auto gate = estimation::ChiSquareGate::make(3, 0.99);
  ASSERT_TRUE(gate.ok());
  auto r = f.update(Eigen::Vector3d(50, 0, 0), Eigen::Matrix3d::Identity() * 0.1, Eigen::Vector3d::Zero(),
                    Eigen::Matrix3d::Zero(), Eigen::Vector3d::Zero(), &*gate);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->accepted);
  EXPECT_EQ(f.offset(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(PoseBiasFilter::create(PoseBiasParams{-1.0, {0.02, 0.02, 0.02}, {1, 1, 3}}).ok());
}

TEST(SpbcNode, RefusesOtherRobotsAndWaitsForAnInitializedTrack) {
  NodeRunner r = NodeRunner::create<nodes::SpbcNode>();
  NodeContext ctx;
  ctx.robot_id = 1;
  ASSERT_TRUE(r.open({}, ctx).ok());
  WorldMeasurements wm;
  wm.robot_id = 2;
  wm.measurements.push_back({Eigen::Vector3d(1, 2, 0.8), Eigen::Matrix3d::Identity(), 0.9f});
  r.set_input("measurements", wm, Stamp{from_seconds(1), 1, 2});
  ASSERT_TRUE(r.process().ok());
  EXPECT_TRUE(r.last_did_not_run());
  EXPECT_NE(r.last_did_not_run_reason().find("accept: own"), std::string::npos);
  wm.robot_id = 1;
  Track tr;  // not initialized
  r.set_input("track", tr);
  r.set_input("measurements", wm, Stamp{from_seconds(1.2), 2, 1});
  ASSERT_TRUE(r.process().ok());
  ASSERT_NE(r.last<BiasEstimate>("bias"), nullptr);
  EXPECT_EQ(r.last<BiasEstimate>("bias")->offset, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.node<nodes::SpbcNode>().stats().no_track, 1u);
  EXPECT_EQ(r.node<nodes::SpbcNode>().stats().updates, 0u);
  // NaN measurement with an initialized track: counted, never used.
  tr.initialized = true;
  tr.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 0.1;
  r.set_input("track", tr);
  wm.measurements[0].z.x() = std::nan("");
  r.set_input("measurements", wm, Stamp{from_seconds(1.4), 3, 1});
  ASSERT_TRUE(r.process().ok());
  EXPECT_EQ(r.node<nodes::SpbcNode>().stats().invalid, 1u);
  EXPECT_EQ(r.node<nodes::SpbcNode>().stats().updates, 0u);
  EXPECT_TRUE(r.last<BiasEstimate>("bias")->offset.allFinite());
}

// The residual is taken against `reference` once one arrived (auto), against `track` before
// that or with residual: track, and never against `track` with residual: reference.
TEST(SpbcNode, ResidualAgainstTheReferenceOnceOneArrived) {
  auto track_at = [](const Eigen::Vector3d& p, double t) {
    Track tr;
    tr.initialized = true;
    tr.time = from_seconds(t);
    tr.state.head<3>() = p;
    tr.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-6;
    return tr;
  };
  // Precise inputs and a wide prior: the offset jumps to the observed residual.
  const std::map<std::string, ParamValue> wide{{"initial_variance", std::vector<double>{1e4, 1e4, 1e4}},
                                               {"measurements_corrected", false}};
  WorldMeasurements wm;
  wm.robot_id = 1;
  wm.measurements.push_back({Eigen::Vector3d(3, 0, 1), Eigen::Matrix3d::Identity() * 1e-4, 0.9f});
  NodeContext ctx;
  ctx.robot_id = 1;
  for (const char* mode : {"auto", "track", "reference"}) {
    NodeRunner r = NodeRunner::create<nodes::SpbcNode>();
    auto p = wide;
    p["residual"] = std::string(mode);
    ASSERT_TRUE(r.open(p, ctx).ok());
    r.set_input("track", track_at(Eigen::Vector3d(0, 0, 1), 1.0));  // fused: residual 3 m
    r.set_input("measurements", wm, Stamp{from_seconds(1), 1, 1});
    ASSERT_TRUE(r.process().ok());
    const auto& st = r.node<nodes::SpbcNode>().stats();
    const std::string m = mode;
    EXPECT_EQ(st.updates_track, m == "reference" ? 0u : 1u) << mode;
    EXPECT_EQ(st.no_track, m == "reference" ? 1u : 0u) << mode;
    // The reference arrives: residual 3 - 1 = 2 m.
    NodeRunner fresh = NodeRunner::create<nodes::SpbcNode>();
    ASSERT_TRUE(fresh.open(p, ctx).ok());
    fresh.set_input("track", track_at(Eigen::Vector3d(0, 0, 1), 1.0));
    fresh.set_input("reference", track_at(Eigen::Vector3d(1, 0, 1), 1.0));
    fresh.set_input("measurements", wm, Stamp{from_seconds(1), 1, 1});
    ASSERT_TRUE(fresh.process().ok());
    const double expect = m == "track" ? 3.0 : 2.0;
    EXPECT_NEAR(fresh.last<BiasEstimate>("bias")->offset.x(), expect, 1e-3) << mode;
    // A later message without a reference packet (stale): auto stays with the reference.
    fresh.clear_input("reference");
    fresh.set_input("measurements", wm, Stamp{from_seconds(1.3), 2, 1});
    ASSERT_TRUE(fresh.process().ok());
    const auto& fs = fresh.node<nodes::SpbcNode>().stats();
    EXPECT_EQ(fs.updates_track, m == "track" ? 2u : 0u) << mode;
    EXPECT_EQ(fs.updates_reference, m == "track" ? 0u : 1u) << mode;
  }
  // The reference is predicted to the measurement's time with the decelerating model.
  NodeRunner r = NodeRunner::create<nodes::SpbcNode>();
  ASSERT_TRUE(r.open(wide, ctx).ok());
  Track moving = track_at(Eigen::Vector3d(0, 0, 1), 0.0);
  moving.state.tail<3>() = Eigen::Vector3d(1, 0, 0);
  r.set_input("reference", moving);
  r.set_input("measurements", wm, Stamp{from_seconds(1), 1, 1});
  ASSERT_TRUE(r.process().ok());
  estimation::ExponentialDecelerationModel model;
  estimation::PersonState s;
  s.mean = moving.state;
  s.covariance = moving.covariance;
  ASSERT_TRUE(model.predict(s, 1.0).ok());
  EXPECT_NEAR(r.last<BiasEstimate>("bias")->offset.x(), 3.0 - s.mean.x(), 1e-3);
  EXPECT_GT(s.mean.x(), 0.5);  // it did move
}

TEST(NoBiasNode, AlwaysZero) {
  NodeRunner r = NodeRunner::create<nodes::NoBiasNode>();
  ASSERT_TRUE(r.open().ok());
  r.set_input("measurements", WorldMeasurements{}, Stamp{1, 1, 1});
  ASSERT_TRUE(r.process().ok());
  ASSERT_NE(r.last<BiasEstimate>("bias"), nullptr);
  EXPECT_TRUE(r.last<BiasEstimate>("bias")->offset.isZero(0));
  EXPECT_TRUE(r.last<BiasEstimate>("bias")->covariance.isZero(0));
}

TEST(Spbc, ConstantTwoMetreOffsetOnOneRobotIsEstimatedAndImprovesTheFusedTrack) {
  const Eigen::Vector3d offset(2.0 * std::cos(0.5), 2.0 * std::sin(0.5), 0.0);
  SimOptions base;
  base.seed = 11;
  base.duration = 150.0;
  base.robot1_offset = offset;
  base.warmup = 60.0;

  SimOptions with = base;
  with.bias = BiasMode::kSpbc;
  SimResult a = run_cooperative_sim(with);
  SimOptions without = base;
  without.bias = BiasMode::kNoBias;
  SimResult b = run_cooperative_sim(without);
  SimOptions none = base;
  none.robot1_offset.setZero();
  none.bias = BiasMode::kNoBias;
  SimResult c = run_cooperative_sim(none);
  for (const auto& f : a.failures) ADD_FAILURE() << f;
  for (const auto& f : b.failures) ADD_FAILURE() << f;

  std::printf("[ spbc ] injected offset on robot 1: (%.3f, %.3f, %.3f) m, |o| = 2 m\n", offset.x(), offset.y(),
              offset.z());
  std::printf("[ spbc ] estimate robot 1: (%.3f, %.3f, %.3f) m, final error %.3f m, mean error over 2nd half %.3f m\n",
              a.bias1.x(), a.bias1.y(), a.bias1.z(), (a.bias1 - offset).norm(), a.bias1_err_mean);
  std::printf("[ spbc ] estimate robot 2 (unbiased): (%.3f, %.3f, %.3f) m\n", a.bias2.x(), a.bias2.y(), a.bias2.z());
  std::printf("[ spbc ] fused RMS error after %.0f s: with SPBC 3D %.3f m 2D %.3f m | no_bias 3D %.3f m 2D %.3f m | "
              "no offset at all 3D %.3f m 2D %.3f m\n",
              base.warmup, a.rms3, a.rms2, b.rms3, b.rms2, c.rms3, c.rms2);
  // What holds with the reference parameters: the offset is partly estimated (the
  // error shrinks from 2 m) and the fused track improves over no_bias.
  EXPECT_LT((a.bias1.head<2>() - offset.head<2>()).norm(), 1.0);
  EXPECT_LT(a.bias1_err_mean, 1.5);
  EXPECT_LT(a.rms2, b.rms2);
  EXPECT_LT(a.rms3, b.rms3);
}

// Steady state of the per-axis offset filter (pose_bias.hpp) with updates every 1/f
// seconds of pseudo-measurement noise R against an unbiased, independent reference that
// observes a constant offset o: at the fixed point of the discrete Riccati recursion
// (P- = b^2 P+ + Qd, K = P- / (P- + R), P+ = (1 - K) P-) the post-update mean obeys
// o+ = (1 - K) b o+ + K o, so  o+ / o = K / (1 - (1 - K) b)  (~ K f / (K f + lambda)).
struct SteadyState {
  double fraction = 0;             ///< discrete, post-update
  double fraction_continuous = 0;  ///< K f / (K f + lambda)
  double gain = 0;                 ///< K per update
};
SteadyState steady_state(double f, double R, double decay_time, double q) {
  const double lambda = std::log(10.0) / decay_time, dt = 1.0 / f;
  const double b = std::exp(-lambda * dt), Qd = q * (1 - b * b) / (2 * lambda);
  double P = 1.0, K = 0;
  for (int i = 0; i < 100000; ++i) {
    const double Pm = b * b * P + Qd;
    K = Pm / (Pm + R);
    P = (1 - K) * Pm;
  }
  SteadyState s;
  s.gain = K;
  s.fraction = K / (1 - (1 - K) * b);
  s.fraction_continuous = K * f / (K * f + lambda);
  return s;
}

const Eigen::Vector3d kOffset(2.0 * std::cos(0.5), 2.0 * std::sin(0.5), 0.0);

// ---- The estimator with an honest measurement model ----------------------------------
// Two robots measure the walking person at 3.89 Hz each (phases 128.5 ms apart) with
// unbiased Gaussian errors of a fixed covariance (robot 1 looks along x, robot 2 along y:
// depth variance 1.5 m^2, lateral 0.1 m^2, vertical 0.8 m^2), displaced by their true
// offset minus the offset their bias node published last (box_to_world's correction).
// Per robot: a bias node (spbc / no_bias), and for spbc a reference tracker (ekf_decel)
// fed only by the other robot's measurements; one fused ekf_decel of both. This isolates
// spbc + reference from the vision model's depth bias (see the vision-sim tests below).
struct SynthOptions {
  std::uint64_t seed = 11;
  double duration = 150, warmup = 60, tail = 30;
  BiasMode robot1 = BiasMode::kSpbc, robot2 = BiasMode::kNoBias;
  std::map<std::string, ParamValue> params;  ///< spbc parameters (both robots)
  /// The person's walking speed, m/s. 0.5 (a slow walk): at 1.4 m/s the single-view
  /// reference tracker lags along its own depth axis, a time-correlated error that adds
  /// about 0.2 m to the offset error (measured: 0.39 vs 0.23 m, 4 seeds, decay 600 s).
  double speed = 0.5;
};
struct SynthResult {
  Eigen::Vector3d bias1 = Eigen::Vector3d::Zero(), bias2 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov1 = Eigen::Matrix3d::Zero();  ///< robot 1's final offset covariance
  Eigen::Vector3d tail1 = Eigen::Vector3d::Zero(), tail2 = Eigen::Vector3d::Zero();  ///< means over the tail
  double err_tail = 0;  ///< mean |bias1 - offset| over the tail
  double rms2 = 0;      ///< fused 2D RMS after warm-up
  std::optional<nodes::SpbcNode::Stats> spbc1;
  std::vector<std::string> failures;
};
SynthResult run_synthetic(const SynthOptions& o) {
  SynthResult res;
  std::mt19937_64 rng(o.seed * 104729 + 3);
  std::normal_distribution<double> n(0.0, 1.0);
  Walker walker(o.seed, o.speed);
  struct R {
    std::uint32_t id;
    Eigen::Vector3d offset;
    Eigen::Matrix3d cov;
    double next;
    std::unique_ptr<NodeRunner> bias, ref;
    Packet last_bias, last_ref;
    std::uint64_t seq = 0;
  };
  std::vector<R> robots(2);
  robots[0] = R{1, kOffset, Eigen::Vector3d(1.5, 0.1, 0.8).asDiagonal(), 0.257, nullptr, nullptr, {}, {}, 0};
  robots[1] = R{2, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 1.5, 0.8).asDiagonal(), 0.3855, nullptr, nullptr, {}, {}, 0};
  auto fail = [&](const std::string& w, const Status& st) {
    if (res.failures.size() < 10) res.failures.push_back(w + ": " + st.to_string());
  };
  for (auto& r : robots) {
    const BiasMode m = r.id == 1 ? o.robot1 : o.robot2;
    NodeContext ctx;
    ctx.robot_id = r.id;
    ctx.node_name = "mav" + std::to_string(r.id) + "/bias";
    r.bias = std::make_unique<NodeRunner>(m == BiasMode::kSpbc ? NodeRunner::create<nodes::SpbcNode>()
                                                               : NodeRunner::create<nodes::NoBiasNode>());
    if (auto st = r.bias->open(m == BiasMode::kSpbc ? o.params : std::map<std::string, ParamValue>{}, ctx); !st.ok())
      fail("open bias", st);
    if (m == BiasMode::kSpbc) {
      NodeContext rc;
      rc.node_name = "mav" + std::to_string(r.id) + "/ref_tracker";
      r.ref = std::make_unique<NodeRunner>(NodeRunner::create<nodes::EkfDecelNode>());
      if (auto st = r.ref->open({}, rc); !st.ok()) fail("open ref_tracker", st);
    }
  }
  NodeRunner fused = NodeRunner::create<nodes::EkfDecelNode>();
  if (auto st = fused.open(); !st.ok()) fail("open tracker", st);
  Packet last_fused;
  double se2 = 0, tail_err = 0;
  int ne = 0, nt = 0;
  const double dt = 0.025;
  for (double t = 0; t < o.duration; t += dt) {
    walker.step(dt);
    for (std::size_t ri = 0; ri < 2; ++ri) {
      R& r = robots[ri];
      if (t + 1e-9 < r.next) continue;
      r.next += 0.257;
      const Eigen::Vector3d applied =
          r.last_bias ? r.last_bias.get<BiasEstimate>()->offset : Eigen::Vector3d::Zero();
      Eigen::Vector3d noise;
      for (int i = 0; i < 3; ++i) noise[i] = std::sqrt(r.cov(i, i)) * n(rng);
      WorldMeasurements wm;
      wm.robot_id = r.id;
      wm.measurements.push_back({walker.position() + r.offset - applied + noise, r.cov, 0.9f});
      const Packet meas = make_packet(std::move(wm), Stamp{from_seconds(t), ++r.seq, r.id});
      r.bias->set_input_packet("measurements", meas);
      if (last_fused) r.bias->set_input_packet("track", last_fused);
      if (r.ref && r.last_ref) r.bias->set_input_packet("reference", r.last_ref);
      if (auto st = r.bias->process(); !st.ok()) fail("bias", st);
      if (auto b = r.bias->take_outputs("bias"); !b.empty()) r.last_bias = b.back();
      R& other = robots[1 - ri];
      if (other.ref) {
        other.ref->set_input_packet("measurements", meas);
        if (auto st = other.ref->process(); !st.ok()) fail("ref_tracker", st);
        if (auto tr = other.ref->take_outputs("track"); !tr.empty()) other.last_ref = tr.back();
      }
      fused.set_input_packet("measurements", meas);
      if (auto st = fused.process(); !st.ok()) fail("tracker", st);
      if (auto tr = fused.take_outputs("track"); !tr.empty()) last_fused = tr.back();
      const Track* ft = last_fused.get<Track>();
      if (ft && ft->initialized && t > o.warmup) {
        se2 += (ft->state.head<2>() - walker.position().head<2>()).squaredNorm();
        ++ne;
      }
      if (ri == 0 && t > o.duration - o.tail) {
        const Eigen::Vector3d b1 = r.last_bias.get<BiasEstimate>()->offset;
        const Eigen::Vector3d b2 =
            robots[1].last_bias ? robots[1].last_bias.get<BiasEstimate>()->offset : Eigen::Vector3d::Zero();
        res.tail1 += b1;
        res.tail2 += b2;
        tail_err += (b1 - kOffset).norm();
        ++nt;
      }
    }
  }
  res.bias1 = robots[0].last_bias.get<BiasEstimate>()->offset;
  res.cov1 = robots[0].last_bias.get<BiasEstimate>()->covariance;
  res.bias2 = robots[1].last_bias.get<BiasEstimate>()->offset;
  if (nt > 0) {
    res.tail1 /= nt;
    res.tail2 /= nt;
    res.err_tail = tail_err / nt;
  }
  if (ne > 0) res.rms2 = std::sqrt(se2 / ne);
  if (o.robot1 == BiasMode::kSpbc) res.spbc1 = robots[0].bias->node<nodes::SpbcNode>().stats();
  return res;
}

void print_synth(const char* label, const SynthResult& a) {
  std::printf("[ spbc ] %s: robot 1 final (%.3f, %.3f, %.3f) error %.3f m | mean over the last 30 s (%.3f, %.3f, "
              "%.3f) error %.3f m, mean |error| %.3f m | robot 2 final (%.3f, %.3f, %.3f) | fused 2D RMS %.3f m\n",
              label, a.bias1.x(), a.bias1.y(), a.bias1.z(), (a.bias1 - kOffset).norm(), a.tail1.x(), a.tail1.y(),
              a.tail1.z(), (a.tail1 - kOffset).norm(), a.err_tail, a.bias2.x(), a.bias2.y(), a.bias2.z(), a.rms2);
}

constexpr int kSeeds = 8;  // seeds 11..18: averages for the statistical claims

// The convergence target in its statistically meaningful form. Robot 2 is unbiased AND the
// anchor (no_bias, e.g. RTK-grade positioning); robot 1 (constant 2 m offset) runs spbc
// against the independent reference. The reference parameters' 30 s decay is a PRIOR that
// offsets are small (stationary std sqrt(q / (2 lambda)) = 0.36 m) and return to zero,
// under which a constant offset is estimated only at a fraction of its value (next test);
// a constant offset needs a model that admits one: decay_time_s = 600 s, the other
// parameters at their reference values (q = 0.02 m^2/s, P0 = 1/1/3 m^2).
// What "within 0.3 m" can mean: with q = 0.02 m^2/s the filter forgets in about
// sqrt(R / (f q)) = 4.5 s, so its own steady-state std is (q R / f)^(1/4) = 0.2-0.3 m per
// axis (about 0.45 m in 3D): a single final estimate is within 0.3 m only by luck. So:
// the MEAN over the last 30 s within 0.3 m (seed 11 and the average over 8 seeds), the
// final error within a small multiple of the filter's own covariance (mean NEES; it is
// above 3 because every update treats the reference's error as new although the tracker's
// error is correlated over seconds), and the fused track better than with no_bias.
TEST(SpbcReference, AnchoredConstantTwoMetreOffsetConvergesWithin30cmWithALongDecay) {
  double tail_err = 0, final_err = 0, rms = 0, rms_nb = 0, nees_mean = 0;
  for (int seed = 11; seed < 11 + kSeeds; ++seed) {
    SynthOptions o;
    o.seed = std::uint64_t(seed);
    o.params = {{"decay_time_s", 600.0}};
    SynthResult a = run_synthetic(o);
    SynthOptions nb = o;
    nb.robot1 = BiasMode::kNoBias;
    SynthResult b = run_synthetic(nb);
    for (const auto& f : a.failures) ADD_FAILURE() << f;
    for (const auto& f : b.failures) ADD_FAILURE() << f;
    const Eigen::Vector3d e = a.bias1 - kOffset;
    const double nees = e.dot(a.cov1.inverse() * e);
    tail_err += (a.tail1 - kOffset).norm() / kSeeds;
    final_err += e.norm() / kSeeds;
    rms += a.rms2 / kSeeds;
    rms_nb += b.rms2 / kSeeds;
    if (seed == 11) {
      print_synth("synthetic, anchored, spbc + reference, decay 600 s, seed 11", a);
      std::printf("[ spbc ]   seed 11: final NEES %.2f, final std (%.3f, %.3f, %.3f) m; fused 2D RMS spbc %.3f m vs "
                  "no_bias %.3f m\n",
                  nees, std::sqrt(a.cov1(0, 0)), std::sqrt(a.cov1(1, 1)), std::sqrt(a.cov1(2, 2)), a.rms2, b.rms2);
      ASSERT_TRUE(a.spbc1.has_value());
      EXPECT_EQ(a.spbc1->updates_track, 0u);  // once a reference came, the fused track is never used
      EXPECT_GT(a.spbc1->updates_reference, 400u);
      EXPECT_LT((a.tail1 - kOffset).norm(), 0.3);
      EXPECT_LT(a.rms2, b.rms2);
    }
    nees_mean += nees / kSeeds;
  }
  std::printf("[ spbc ] synthetic, anchored, decay 600 s, %d seeds: mean over the last 30 s error %.3f m (avg), final "
              "error %.3f m (avg), final NEES %.2f (avg; 3 if the covariance were honest); fused 2D RMS spbc %.3f "
              "m vs no_bias %.3f m\n",
              kSeeds, tail_err, final_err, nees_mean, rms, rms_nb);
  EXPECT_LT(tail_err, 0.3);
  EXPECT_LT(nees_mean, 4 * 3.0);
  EXPECT_LT(rms, 0.8 * rms_nb);
}

// Reference defaults (decay to 10 % in 30 s): the estimate of the constant offset settles
// at the closed-form fraction, per axis, with f = updates per second and R the effective
// (information-averaged) pseudo-measurement noise of the run; measured as the mean over
// the second half and 8 seeds (one run's 30 s mean scatters by ~0.1 m).
TEST(SpbcReference, AnchoredReferenceDefaultsEstimateTheClosedFormFraction) {
  Eigen::Vector2d measured = Eigen::Vector2d::Zero(), predicted = Eigen::Vector2d::Zero(),
                  continuous = Eigen::Vector2d::Zero();
  for (int seed = 11; seed < 11 + kSeeds; ++seed) {
    SynthOptions o;
    o.seed = std::uint64_t(seed);
    o.tail = 0.5 * o.duration;
    SynthResult a = run_synthetic(o);
    for (const auto& f : a.failures) ADD_FAILURE() << f;
    ASSERT_TRUE(a.spbc1.has_value());
    const auto& s = *a.spbc1;
    ASSERT_GT(s.updates, 400u);
    const double f = double(s.updates) / o.duration;
    for (int i = 0; i < 2; ++i) {
      const double R = double(s.updates) / s.information_sum[i];
      const SteadyState ss = steady_state(f, R, 30.0, 0.02);
      measured[i] += a.tail1[i] / kOffset[i] / kSeeds;
      predicted[i] += ss.fraction / kSeeds;
      continuous[i] += ss.fraction_continuous / kSeeds;
      if (seed == 11) {
        std::printf("[ spbc ]   seed 11 axis %c: f %.2f Hz, R %.3f m^2, K %.4f: closed form %.3f (K f / (K f + "
                    "lambda) %.3f) = %.3f m; measured (2nd-half mean) %.3f = %.3f m\n",
                    "xyz"[i], f, R, ss.gain, ss.fraction, ss.fraction_continuous, ss.fraction * kOffset[i],
                    a.tail1[i] / kOffset[i], a.tail1[i]);
      }
    }
  }
  for (int i = 0; i < 2; ++i) {
    std::printf("[ spbc ] synthetic, anchored, reference defaults, %d seeds, axis %c: fraction of the offset "
                "estimated %.3f, closed form %.3f (continuous %.3f)\n",
                kSeeds, "xyz"[i], measured[i], predicted[i], continuous[i]);
    EXPECT_NEAR(measured[i], predicted[i], 0.1 * predicted[i]) << "axis " << i;
  }
}

// The relative-observability limit: both robots run spbc (symmetric priors, reference
// defaults), each against a reference of the other's measurements. Only o1 - o2 is
// observed; the common part o1 + o2 is held by the decay prior alone (towards 0), so robot
// 1's 2 m offset is split between the two. The relative offset converges (to 2 g / (2 g +
// lambda) of the truth: both filters pull on it); each alone does not (printed only).
TEST(SpbcReference, BothRobotsEstimatingObserveOnlyTheirRelativeOffset) {
  Eigen::Vector3d rel = Eigen::Vector3d::Zero(), o1 = Eigen::Vector3d::Zero(), o2 = Eigen::Vector3d::Zero();
  for (int seed = 11; seed < 11 + kSeeds; ++seed) {
    SynthOptions o;
    o.seed = std::uint64_t(seed);
    o.robot2 = BiasMode::kSpbc;
    SynthResult a = run_synthetic(o);
    for (const auto& f : a.failures) ADD_FAILURE() << f;
    rel += (a.tail1 - a.tail2) / kSeeds;
    o1 += a.tail1 / kSeeds;
    o2 += a.tail2 / kSeeds;
    if (seed == 11) {
      print_synth("synthetic, both robots spbc + reference, reference defaults, seed 11", a);
      const Eigen::Vector3d r = a.tail1 - a.tail2;
      std::printf("[ spbc ]   seed 11: relative o1 - o2 over the last 30 s (%.3f, %.3f, %.3f) error %.3f m; final "
                  "error %.3f m\n",
                  r.x(), r.y(), r.z(), (r - kOffset).norm(), ((a.bias1 - a.bias2) - kOffset).norm());
      EXPECT_LT((r - kOffset).norm(), 0.4);
    }
  }
  std::printf("[ spbc ] synthetic, both spbc, %d seeds (last 30 s means): o1 - o2 (%.3f, %.3f, %.3f) error %.3f m | "
              "split: o1 (%.3f, %.3f, %.3f) error %.3f m, o2 (%.3f, %.3f, %.3f) error %.3f m (truth 0), o1 + o2 "
              "|%.3f| m\n",
              kSeeds, rel.x(), rel.y(), rel.z(), (rel - kOffset).norm(), o1.x(), o1.y(), o1.z(),
              (o1 - kOffset).norm(), o2.x(), o2.y(), o2.z(), o2.norm(), (o1 + o2).norm());
  EXPECT_LT((rel - kOffset).norm(), 0.3);
}

// ---- The same with the vision model (box_to_world, paper detector noise) -------------
// Robot 1 spbc + reference (a tracker of robot 2's measurements), robot 2 the no_bias
// anchor, decay 600 s, the WORLD residual (update_space: world; the image-space update
// that removes this bias is tested at the end of this file). Here the 0.3 m target is NOT met (measured, seed 11: about 1.2 m
// final, 1.1 m over the last 30 s; 4 seeds: 1.5 m): with fixed viewing directions each
// horizontal offset component is seen through ONE monocular depth - along robot 1's ray
// through its own measurement, along robot 2's through the single-robot reference - and
// both are biased by about 10 % of the range toward the camera (the chi-square/Kalman
// weighting by a covariance that grows with the measured depth favours the measurements
// that came out too near). The error scales with the detector noise (4 seeds: 1.52, 0.62,
// 0.33, 0.22 m for edge noise x1, x0.7, x0.5, x0.35). What holds is asserted.
SimOptions anchored_vision(std::map<std::string, ParamValue> params = {}) {
  SimOptions o;
  o.seed = 11;
  o.duration = 150.0;
  o.warmup = 60.0;
  o.tail = 30.0;
  o.robot1_offset = kOffset;
  o.bias = BiasMode::kSpbc;
  o.robot2_bias = BiasMode::kNoBias;
  o.reference = true;
  o.bias_params = std::move(params);
  return o;
}

TEST(SpbcReference, VisionAnchoredWithLongDecayImprovesTheFusedTrackButMissesThe30cmTarget) {
  SimResult a = run_cooperative_sim(anchored_vision({{"decay_time_s", 600.0}}));
  SimResult d = run_cooperative_sim(anchored_vision());
  SimOptions nb = anchored_vision();
  nb.bias = BiasMode::kNoBias;
  SimResult b = run_cooperative_sim(nb);
  SimOptions quiet = anchored_vision({{"decay_time_s", 600.0}});
  quiet.edge_noise_scale = 0.35;
  SimResult q = run_cooperative_sim(quiet);
  for (const SimResult* r : {&a, &b, &d, &q})
    for (const auto& f : r->failures) ADD_FAILURE() << f;
  auto line = [](const char* label, const SimResult& r) {
    std::printf("[ spbc ] vision, anchored, %s: robot 1 final (%.3f, %.3f, %.3f) error %.3f m | last 30 s mean (%.3f, "
                "%.3f, %.3f) error %.3f m, mean |error| %.3f m | fused RMS 3D %.3f 2D %.3f m\n",
                label, r.bias1.x(), r.bias1.y(), r.bias1.z(), (r.bias1 - kOffset).norm(), r.bias1_tail.x(),
                r.bias1_tail.y(), r.bias1_tail.z(), (r.bias1_tail - kOffset).norm(), r.bias1_err_tail, r.rms3, r.rms2);
  };
  line("spbc + reference, decay 600 s", a);
  line("spbc + reference, reference defaults", d);
  line("robot 1 no_bias", b);
  line("spbc + reference, decay 600 s, edge noise x0.35", q);
  SimOptions rescaled = anchored_vision({{"decay_time_s", 600.0}});
  rescaled.depth_rescale = true;
  SimResult rs = run_cooperative_sim(rescaled);
  for (const auto& f : rs.failures) ADD_FAILURE() << f;
  line("spbc + reference, decay 600 s, trackers with depth_rescale", rs);
  EXPECT_LT(a.rms2, b.rms2);
  EXPECT_LT(a.rms3, b.rms3);
  EXPECT_LT(d.rms2, b.rms2);
  EXPECT_LT(a.bias1_err_tail, 2.0);  // better than no correction (2 m)
  EXPECT_LT(q.bias1_err_tail, a.bias1_err_tail);
}

}  // namespace
}  // namespace mcdt::simtest


namespace mcdt::simtest {
namespace {

// ---- Image-space offset updates (PoseBiasFilter::update_box) ---------------------------
// One robot at the paper's geometry (8 m out, 8 m up, camera 45 deg down) sees a standing
// person through a fixed ROI three times the box height, with the paper's edge noise;
// its reported position carries a constant 2 m offset. The reference is exact, so only
// the offset estimator is under test: 5000 boxes, constant-offset model (no decay, q = 0).
struct StaticImageResult {
  Eigen::Vector3d offset;
  Eigen::Matrix3d covariance;
};
StaticImageResult static_image_offset(bool pose_noise, bool linearise_at_previous, std::uint64_t seed) {
  const CameraInfo cam = reference_camera();
  const Eigen::Vector3d P(0, 0, 0.845);
  const Pose truth = observer_pose(P, 0.0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  estimation::PoseBiasParams bp;
  bp.decay_time = std::numeric_limits<double>::infinity();
  bp.process_noise.setZero();
  estimation::PoseBiasFilter f(bp);
  f.reset(0);
  const BoundingBox tb = *true_box(cam, truth, P, 1.69);
  RegionOfInterest roi;
  roi.height = 3.0 * tb.height();
  roi.width = roi.height * 4.0 / 3.0;
  roi.x = tb.center_u() - 0.5 * roi.width;
  roi.y = 0.5 * (tb.top + tb.bottom) - 0.5 * roi.height;
  std::optional<Pose> previous;
  for (int k = 0; k < 5000; ++k) {
    auto nb = noisy_box(tb, roi, rng, false);
    if (!nb) continue;
    geometry::BoxObservation obs;
    obs.box = *nb;
    obs.edge_variances = geometry::edge_variances(*nb, geometry::ImageRect{roi.x, roi.y, roi.width, roi.height});
    obs.intrinsics = cam.intrinsics;
    obs.mount = cam.mount;
    // Reported = true + offset (+ white noise of the reference's 0.06 m^2 per axis),
    // corrected by the offset published so far.
    const Eigen::Vector3d applied = f.offset();
    obs.pose.pose = truth;
    obs.pose.pose.position += kOffset - applied;
    obs.pose.covariance = geometry::Matrix6d::Identity() * 1e-8;
    if (pose_noise) {
      for (int i = 0; i < 3; ++i) obs.pose.pose.position[i] += std::sqrt(0.06) * n(rng);
      obs.pose.covariance.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * 0.06;
    }
    if (linearise_at_previous && previous) obs.linearization_pose = *previous;
    previous = obs.pose.pose;
    auto r = f.update_box(obs, P, Eigen::Matrix3d::Identity() * 1e-8, applied);
    if (!r.ok()) {
      ADD_FAILURE() << r.status().to_string();
      break;
    }
  }
  return {f.offset(), f.covariance()};
}

TEST(PoseBiasFilterImage, ConstantOffsetFromBoxesIsUnbiasedWhenLinearisedAwayFromThisFramesPoseNoise) {
  const StaticImageResult clean = static_image_offset(false, false, 5);
  const StaticImageResult at_reported = static_image_offset(true, false, 5);
  const StaticImageResult at_previous = static_image_offset(true, true, 5);
  auto line = [](const char* label, const StaticImageResult& r) {
    const Eigen::Vector3d e = r.offset - kOffset;
    std::printf("[ spbc ] image space, static, %s: offset (%.3f, %.3f, %.3f) error %.3f m, sd (%.3f, %.3f, %.3f) m, "
                "NEES %.1f\n",
                label, r.offset.x(), r.offset.y(), r.offset.z(), e.norm(), std::sqrt(r.covariance(0, 0)),
                std::sqrt(r.covariance(1, 1)), std::sqrt(r.covariance(2, 2)), e.dot(r.covariance.inverse() * e));
  };
  line("no pose noise", clean);
  line("white pose noise, Jacobians at the reported pose", at_reported);
  line("white pose noise, Jacobians at the previous pose", at_previous);
  // Honest covariance without pose noise: the error is within chi-square(3) 99.9 % (16.3).
  const Eigen::Vector3d e0 = clean.offset - kOffset;
  EXPECT_LT(e0.dot(clean.covariance.inverse() * e0), 16.3);
  EXPECT_LT(e0.norm(), 0.1);
  // Linearised at the reported pose, the pose noise leaks into the range (errors in
  // variables): the mechanism linearization_pose exists for.
  EXPECT_GT((at_reported.offset - kOffset).norm(), 0.5);
  EXPECT_LT((at_previous.offset - kOffset).norm(), 0.1);
}

// The vision simulation with the image-space offset update: robot 1 (2 m offset) runs
// spbc with update_space image against a reference tracker of robot 2's measurements;
// robot 2 is the no_bias anchor; the trackers update in image space too. The offset is
// constant, so the bias model admits one (no decay, q = 2e-4 m^2/s); the world-space
// residual with the same model and depth_rescale trackers is the comparison.
TEST(SpbcReference, VisionAnchoredImageSpaceEstimatesTheConstantOffset) {
  const std::map<std::string, ParamValue> constant{{"decay_time_s", 1e9},
                                                   {"process_noise", std::vector<double>{2e-4, 2e-4, 2e-4}}};
  Eigen::Vector3d mean_image = Eigen::Vector3d::Zero(), mean_world = Eigen::Vector3d::Zero();
  double err_image = 0, err_world = 0, err_exact = 0, rms_image = 0, rms_world = 0, rms_nb = 0;
  for (int seed = 11; seed < 11 + kSeeds; ++seed) {
    auto image_params = constant;
    image_params["update_space"] = std::string("image");
    SimOptions im = anchored_vision(image_params);
    im.seed = std::uint64_t(seed);
    im.tracker_update_space = "image";
    SimOptions wo = anchored_vision(constant);
    wo.seed = std::uint64_t(seed);
    wo.depth_rescale = true;
    SimOptions nb = im;
    nb.bias = BiasMode::kNoBias;
    SimOptions ex = im;
    ex.exact_reference = true;
    const SimResult a = run_cooperative_sim(im), b = run_cooperative_sim(wo), c = run_cooperative_sim(nb),
                    x = run_cooperative_sim(ex);
    err_exact += (x.bias1_tail - kOffset).norm() / kSeeds;
    for (const SimResult* r : {&a, &b, &c, &x})
      for (const auto& f : r->failures) ADD_FAILURE() << f;
    ASSERT_TRUE(a.spbc1.has_value());
    EXPECT_GT(a.spbc1->box_updates, 400u);
    EXPECT_EQ(a.spbc1->without_box, 0u);
    mean_image += a.bias1_tail / kSeeds;
    mean_world += b.bias1_tail / kSeeds;
    err_image += (a.bias1_tail - kOffset).norm() / kSeeds;
    err_world += (b.bias1_tail - kOffset).norm() / kSeeds;
    rms_image += a.rms2 / kSeeds;
    rms_world += b.rms2 / kSeeds;
    rms_nb += c.rms2 / kSeeds;
  }
  std::printf("[ spbc ] vision, anchored, constant-offset model, %d seeds: image space: last-30-s mean error %.3f m "
              "(avg over seeds), mean of the seeds (%.3f, %.3f, %.3f) error %.3f m, fused 2D RMS %.3f m | world "
              "space + depth_rescale: %.3f m, (%.3f, %.3f, %.3f) error %.3f m, RMS %.3f m | image trackers, robot 1 "
              "no_bias: RMS %.3f m | image space against the exact reference: %.3f m\n",
              kSeeds, err_image, mean_image.x(), mean_image.y(), mean_image.z(), (mean_image - kOffset).norm(),
              rms_image, err_world, mean_world.x(), mean_world.y(), mean_world.z(), (mean_world - kOffset).norm(),
              rms_world, rms_nb, err_exact);
  EXPECT_LT((mean_image - kOffset).norm(), 0.3);  // no systematic error left
  EXPECT_LT(err_exact, 0.3);  // the estimator itself, without the reference's error
  EXPECT_LT(err_image, 0.6 * err_world);
  EXPECT_LT(rms_image, rms_nb);
}

}  // namespace
}  // namespace mcdt::simtest
