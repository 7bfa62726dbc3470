// The formation MPC's cost per control cycle (issue 13's target: <= 0.2 ms for 16 steps).
//
//   build/bin/mcdt_control_bench
//
// BM_BoxQp: one axis's condensed QP, 16 accelerations, from rest toward a goal 6 m away
// (acceleration bounds and the soft velocity limit active), cold and warm started.
// BM_NLopt/<algorithm>: the same objective and gradient given to NLopt (bound-constrained
// gradient methods), for the solver decision in plugins/controller/formation_mpc/README.md;
// the counter `kkt` is the residual each reaches. BM_FormationMpcCycle/<robots>: one
// whole process() of the node (reference, three axes, repulsion), with robots - 1
// teammates all inside the repulsion radius.

#include <cmath>

#include <benchmark/benchmark.h>

#include <mcdt/control/box_qp.hpp>
#include <mcdt/control/double_integrator_mpc.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/track.hpp>
#include <mcdt/testing/node_runner.hpp>

#include "formation_mpc_node.hpp"

#ifdef MCDT_HAVE_NLOPT
#include <nlopt.h>
#endif

namespace {

using namespace mcdt::control;

BoxQp typical_problem() {
  auto mpc = DoubleIntegratorMpc::create({});
  const int n = mpc->params().steps;
  auto qp = mpc->problem({0.0, 0.5}, Eigen::VectorXd::Constant(n, 6.0), Eigen::VectorXd::Zero(n), {5.0, 3.0});
  return std::move(*qp);
}

void BM_BoxQp(benchmark::State& state) {
  const BoxQp qp = typical_problem();
  const bool warm = state.range(0) != 0;
  Eigen::VectorXd start;
  if (warm) start = solve_box_qp(qp)->x;  // the previous cycle's plan, as a warm start
  int iterations = 0;
  double kkt = 0;
  for (auto _ : state) {
    auto sol = solve_box_qp(qp, start);
    benchmark::DoNotOptimize(sol);
    iterations = sol->iterations;
    kkt = sol->kkt_residual;
  }
  state.counters["iterations"] = iterations;
  state.counters["kkt"] = kkt;
}
BENCHMARK(BM_BoxQp)->Arg(0)->Arg(1)->ArgName("warm")->Unit(benchmark::kMicrosecond);

#ifdef MCDT_HAVE_NLOPT
double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  const auto& qp = *static_cast<const BoxQp*>(data);
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = box_qp_gradient(qp, xv);
  return box_qp_objective(qp, xv);
}

void BM_NLopt(benchmark::State& state) {
  const BoxQp qp = typical_problem();
  const auto algorithm = static_cast<nlopt_algorithm>(state.range(0));
  const unsigned n = static_cast<unsigned>(qp.g.size());
  double kkt = 0;
  for (auto _ : state) {
    nlopt_opt opt = nlopt_create(algorithm, n);
    nlopt_set_lower_bounds(opt, qp.lb.data());
    nlopt_set_upper_bounds(opt, qp.ub.data());
    nlopt_set_min_objective(opt, nlopt_objective, const_cast<BoxQp*>(&qp));
    nlopt_set_ftol_rel(opt, 1e-14);
    nlopt_set_xtol_rel(opt, 1e-10);
    nlopt_set_maxeval(opt, 5000);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    double f = 0;
    nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    benchmark::DoNotOptimize(f);
    kkt = box_qp_kkt_residual(qp, x);
  }
  state.counters["kkt"] = kkt;
  state.SetLabel(nlopt_algorithm_name(algorithm));
}
BENCHMARK(BM_NLopt)->Arg(NLOPT_LD_LBFGS)->Arg(NLOPT_LD_SLSQP)->Arg(NLOPT_LD_CCSAQ)->Arg(NLOPT_LD_MMA)
    ->Unit(benchmark::kMicrosecond);
#endif

mcdt::PoseWithCovariance pose_at(const Eigen::Vector3d& p) {
  mcdt::PoseWithCovariance pose;
  pose.pose.position = p;
  return pose;
}

void BM_FormationMpcCycle(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  auto runner = mcdt::testing::NodeRunner::create<FormationMpcNode>();
  mcdt::NodeContext ctx;
  ctx.robot_id = 1;
  if (!runner.open({}, ctx).ok()) state.SkipWithError("open failed");
  runner.set_now(0);
  // Teammates 1-3 m away around the robot (all repel), each stored by one run.
  for (int j = 2; j <= robots; ++j) {
    const double a = 2 * M_PI * j / robots;
    runner.set_input("teammates", pose_at({-10 + (1 + j % 3) * std::cos(a), (1 + j % 3) * std::sin(a), 8}),
                     mcdt::Stamp{0, 0, static_cast<std::uint32_t>(j)});
    (void)runner.process();
  }
  runner.clear_input("teammates");
  runner.set_input("pose", pose_at({-10, 1, 6}));
  mcdt::Track track;
  track.initialized = true;
  track.state << 0, 0, 0.85, 1.2, 0.4, 0;
  track.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 0.05;
  for (auto _ : state) {
    runner.set_input("track", track);
    benchmark::DoNotOptimize(runner.process());
  }
  state.counters["teammates"] = robots - 1;
}
BENCHMARK(BM_FormationMpcCycle)->Arg(1)->Arg(3)->Arg(8)->ArgName("robots")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
