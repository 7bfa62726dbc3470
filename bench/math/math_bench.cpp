// Per-call cost of the shared SDK math: box -> world measurement with covariance,
// back-projection, active ROI, EKF predict/update, out-of-sequence insertion.
//
//   build-math/bin/mcdt_math_bench --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include "mcdt/estimation/decelerating_model.hpp"
#include "mcdt/estimation/kalman.hpp"
#include "mcdt/estimation/oos_filter.hpp"
#include "mcdt/geometry/active_roi.hpp"
#include "mcdt/geometry/back_projection.hpp"
#include "mcdt/geometry/box_measurement.hpp"

namespace {

using namespace mcdt::geometry;
using namespace mcdt::estimation;

struct Setup {
  CameraIntrinsics K = CameraIntrinsics::reference_simulated();
  CameraMount mount = CameraMount::reference();
  PoseWithCovariance robot;
  BoundingBox box{380, 560, 1000, 1060};
  EdgeVariances ev;
  Setup() {
    robot.pose.position = {-8, 0, 8};
    robot.covariance.diagonal() << 0.06, 0.06, 0.01, 7.6e-5, 7.6e-5, 3e-4;
    ev = edge_variances(box, ImageRect{850, 250, 480, 360});
  }
};

void BM_BoxToWorldUnscented(benchmark::State& state) {
  Setup s;
  for (auto _ : state) {
    auto m = box_to_world(s.box, s.ev, s.K, s.mount, s.robot);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BoxToWorldUnscented);

void BM_BoxToWorldUnscentedUncertainMount(benchmark::State& state) {
  Setup s;
  Matrix6d mc = Matrix6d::Zero();
  mc.diagonal() << 1e-4, 1e-4, 1e-4, 7.6e-5, 7.6e-5, 7.6e-5;
  s.mount.covariance = mc;
  for (auto _ : state) {
    auto m = box_to_world(s.box, s.ev, s.K, s.mount, s.robot);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BoxToWorldUnscentedUncertainMount);

void BM_BoxToWorldUnscentedDistorted(benchmark::State& state) {
  Setup s;
  s.K.k1 = -0.12;
  s.K.k2 = 0.19;
  for (auto _ : state) {
    auto m = box_to_world(s.box, s.ev, s.K, s.mount, s.robot);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BoxToWorldUnscentedDistorted);

void BM_BoxToWorldFirstOrder(benchmark::State& state) {
  Setup s;
  for (auto _ : state) {
    auto m = box_to_world(s.box, s.ev, s.K, s.mount, s.robot, {},
                          {Propagation::kFirstOrder, MeasurementMean::kPropagated});
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BoxToWorldFirstOrder);

void BM_BackProjectWithCovariance(benchmark::State& state) {
  Setup s;
  const Eigen::Vector3d p(0, 0, 0.845);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 0.3;
  for (auto _ : state) {
    auto px = back_project(s.K, s.robot, s.mount, p, P);
    benchmark::DoNotOptimize(px);
  }
}
BENCHMARK(BM_BackProjectWithCovariance);

void BM_BackProjectUnscented(benchmark::State& state) {
  Setup s;
  const Eigen::Vector3d p(0, 0, 0.845);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 0.3;
  for (auto _ : state) {
    auto px = back_project(s.K, s.robot, s.mount, p, P, Propagation::kUnscented);
    benchmark::DoNotOptimize(px);
  }
}
BENCHMARK(BM_BackProjectUnscented);

void BM_ActiveRoi(benchmark::State& state) {
  Setup s;
  const Eigen::Vector3d p(0, 0, 0.845);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 0.3;
  for (auto _ : state) {
    auto roi = compute_active_roi(s.K, s.robot, s.mount, p, P);
    benchmark::DoNotOptimize(roi);
  }
}
BENCHMARK(BM_ActiveRoi);

PersonState start_state() {
  const ExponentialDecelerationModel m;
  PersonState s = m.initial_state({1, 2, 0.85}, 0.0);
  s.mean.tail<3>() << 0.5, 0.2, 0;
  return s;
}

void BM_EkfUpdatePositionJoseph(benchmark::State& state) {
  const PersonState s0 = start_state();
  const Eigen::Vector3d z(1.2, 2.1, 0.8);
  Eigen::Matrix3d R;
  R << 0.5, 0.1, 0, 0.1, 0.3, 0.05, 0, 0.05, 0.2;
  PersonState s = s0;
  for (auto _ : state) {
    s.mean = s0.mean;  // same work every call, without copying in a new covariance
    auto r = update_position(s, z, R);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfUpdatePositionJoseph);

void BM_EkfUpdateGenericJoseph(benchmark::State& state) {
  const PersonState s0 = start_state();
  const Eigen::Vector3d z(1.2, 2.1, 0.8);
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 0.3;
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>().setIdentity();
  PersonState s = s0;
  for (auto _ : state) {
    s.mean = s0.mean;
    auto r = kalman_update<6, 3>(s, z, R, H);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfUpdateGenericJoseph);

void BM_EkfPredictDecelerating(benchmark::State& state) {
  const ExponentialDecelerationModel m;
  PersonState s = start_state();
  double t = 0;
  for (auto _ : state) {
    t += 0.25;
    auto st = m.predict(s, t);
    benchmark::DoNotOptimize(st);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfPredictDecelerating);

void BM_EkfPredictUpdateCycle(benchmark::State& state) {
  const ExponentialDecelerationModel m;
  PersonState s = start_state();
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 0.3;
  double t = 0;
  for (auto _ : state) {
    t += 0.125;
    auto st = m.predict(s, t);
    auto r = update_position(s, Eigen::Vector3d(1 + 0.01 * t, 2, 0.85), R);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfPredictUpdateCycle);

void BM_OosInsertInOrder(benchmark::State& state) {
  const ExponentialDecelerationModel m;
  OutOfSequenceFilter f(m, start_state());
  PositionMeasurement pm;
  pm.R = Eigen::Matrix3d::Identity() * 0.3;
  double t = 0;
  for (auto _ : state) {
    t += 0.125;
    pm.time = t;
    pm.z = Eigen::Vector3d(1 + 0.01 * t, 2, 0.85);
    auto r = f.insert(pm);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OosInsertInOrder);

void BM_OosInsertLate300ms(benchmark::State& state) {
  // Every second measurement arrives 300 ms late (capacity 30, 8 Hz): re-filters ~3 entries.
  const ExponentialDecelerationModel m;
  OutOfSequenceFilter f(m, start_state());
  PositionMeasurement pm;
  pm.R = Eigen::Matrix3d::Identity() * 0.3;
  double t = 1.0;
  int k = 0;
  for (auto _ : state) {
    t += 0.125;
    pm.time = (k++ % 2) ? t - 0.3 : t;
    pm.z = Eigen::Vector3d(1 + 0.01 * t, 2, 0.85);
    auto r = f.insert(pm);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OosInsertLate300ms);

}  // namespace

BENCHMARK_MAIN();
