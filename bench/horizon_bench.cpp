// One step of the SQP (control/sqp_control.hpp) at horizons N = 1, 5, 10, 20 on the thesis 4.5 problem (Baxter, b = 4,
// alpha = 0.9, T = 0.05 s) with the trust box epsilon = 0.1 rad/s and smoothing weight 0.01 (examples/
// horizon_scleronomic.yaml), at N = 5, 10, 20 and tolerances 1e-10 (default) and 1e-6, beside the one-step SQP of
// eq 3.83 at the same epsilon. Each benchmark cycles through the 400 states of a real 20 s closed loop of the same
// controller (ideal plant), so the warm start by shifting sees the states it would see in the loop; per-step median_us
// / p99_us from StepTimer. The kinematic_* cases cycle the states of the same loop on the example's kinematic plant (10
// Hz velocity loop, 10 ms latency, 14-bit encoders): the measured angles are not where the plan put them, so the
// shifted start misses the equalities by ~1e-4 m and a step takes more SQP iterations. The *_dense cases run the
// dense BFGS model of the Hessian in place of the stagewise one.
// horizon_floor: on the kinematic states at N = 10, 20 and 50, the least work of any SQP with exact first derivatives
// (support/step_floor.hpp; docs/performance.md, "The floor of a step"): two evaluations of the program and one QP
// subproblem, from the controller's own warm starts. horizon_working_set: that QP's final working set solved over the
// stages by a Riccati recursion with stage constraints (support/stage_kkt.hpp), what a warm-started active-set QP over
// the stages pays per working set. riccati_pass: one Riccati factorisation and solve over 10, 20 and
// 50 stages with the horizon's dimensions (support/riccati_pass.hpp), what one iteration of a stagewise QP costs at
// least (docs/performance.md, "A stagewise QP at these sizes"). horizon_newton: the iterations an SQP with the exact
// Hessian takes on the kinematic states (support/newton_bound.hpp; docs/performance.md, "The N = 10 step at 1e-8").
//   build/bench/horizon_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <algorithm>

#include "holotrack/control/method.hpp"
#include "support/loop_timing.hpp"
#include "support/newton_bound.hpp"
#include "support/riccati_pass.hpp"
#include "support/step_floor.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

std::vector<LoopState> loop_states(const task::TrackingProblem& problem, const control::MethodSpec& method,
                                   bool kinematic) {
  auto recorder = control::make_controller(problem, method);
  return kinematic ? record_horizon_example_plant_states(*recorder, problem, 400)
                   : record_states(*recorder, problem, 400);
}

void horizon_step(benchmark::State& state, int horizon, double tolerance, bool kinematic = false, double metric = 1.0,
                  bool stagewise_hessian = true) {
  const auto problem = thesis_4_5_problem(0.05);
  auto method = horizon_example_method(horizon, tolerance, metric);
  method.sqp.stagewise_hessian = stagewise_hessian;
  const auto states = loop_states(problem, method, kinematic);
  auto controller = control::make_controller(problem, method);
  time_loop_steps(state, *controller, states, 1 << 18);
}

// The floor of a step (header), from the warm starts the controller takes on these states.
void horizon_floor(benchmark::State& state, int horizon, double tolerance) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto method = horizon_example_method(horizon, tolerance);
  const auto states = loop_states(problem, method, true);
  time_step_floor(state, problem, method.sqp, states, controller_warm_starts(problem, method.sqp, states));
}

// The first QP's working set solved over the stages (support/step_floor.hpp), on the same states.
void horizon_working_set(benchmark::State& state, int horizon, double tolerance) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto method = horizon_example_method(horizon, tolerance);
  const auto states = loop_states(problem, method, true);
  time_stage_working_set(state, problem, method.sqp, states, controller_warm_starts(problem, method.sqp, states));
}

// The iterations of an SQP with the exact Hessian on the same states from the same warm starts (support/
// newton_bound.hpp), beside the controller's quasi-Newton ones: one pass over the 400 states, not timed.
void horizon_newton(benchmark::State& state, int horizon, double tolerance, double rho) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto method = horizon_example_method(horizon, tolerance);
  const auto states = loop_states(problem, method, true);
  count_newton_iterations(state, problem, method.sqp, states, controller_warm_starts(problem, method.sqp, states), rho);
}

// One Riccati pass over N stages (support/riccati_pass.hpp): the least linear algebra of one interior-point iteration
// of a stagewise QP with the horizon's dimensions, to set beside the dense QP's share of horizon_floor (qp_mean_us).
// Checked first against the dense KKT solve of the same random instance (kkt_check_error: the largest difference of
// the inputs relative to their largest entry).
void riccati_pass(benchmark::State& state, int horizon) {
  const StagewiseLq lq = random_stagewise_lq(horizon, 7);
  RiccatiPass pass(horizon);
  Eigen::VectorXd inputs(7 * horizon);
  pass.solve(lq, inputs);
  const Eigen::VectorXd dense = dense_kkt_inputs(lq);
  const double error = (inputs - dense).lpNorm<Eigen::Infinity>() / std::max(1.0, dense.lpNorm<Eigen::Infinity>());
  if (!(error < 1e-9)) {  // both are backward stable on this well-conditioned instance
    state.SkipWithError("the Riccati pass disagrees with the dense KKT solve");
    return;
  }
  for (auto _ : state) {
    pass.solve(lq, inputs);
    benchmark::DoNotOptimize(inputs.data());
    benchmark::ClobberMemory();
  }
  state.counters["kkt_check_error"] = error;
}

// The names are benchmark names (tol1e-10), not expressions for clang-format to space out.
// clang-format off
BENCHMARK_CAPTURE(horizon_step, one_step_sqp_tol1e-10, 1, 1e-10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, horizon_5_tol1e-10, 5, 1e-10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, horizon_10_tol1e-10, 10, 1e-10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, horizon_20_tol1e-10, 20, 1e-10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, one_step_sqp_tol1e-6, 1, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, horizon_5_tol1e-6, 5, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, horizon_10_tol1e-6, 10, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, horizon_20_tol1e-6, 20, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_5_tol1e-6, 5, 1e-6, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_10_tol1e-6, 10, 1e-6, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_20_tol1e-6, 20, 1e-6, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_10_tol1e-8, 10, 1e-8, true)->Unit(benchmark::kMicrosecond);
// The dense BFGS model in place of the stagewise one (docs/performance.md, "The stagewise Hessian model"), each on
// its own loop's states.
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_10_tol1e-6_dense, 10, 1e-6, true, 1.0, false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_10_tol1e-8_dense, 10, 1e-8, true, 1.0, false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_20_tol1e-6_dense, 20, 1e-6, true, 1.0, false)
    ->Unit(benchmark::kMicrosecond);
// The starting Hessian mu I of the horizon before the merge (horizon_metric 1e-3), for docs/methods.md's choice.
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_10_tol1e-6_metric1e-3, 10, 1e-6, true, 1e-3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_20_tol1e-6_metric1e-3, 20, 1e-6, true, 1e-3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_floor, kinematic_horizon_10_tol1e-6, 10, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_floor, kinematic_horizon_10_tol1e-8, 10, 1e-8)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_floor, kinematic_horizon_20_tol1e-6, 20, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_floor, kinematic_horizon_50_tol1e-6, 50, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_working_set, kinematic_horizon_10_tol1e-6, 10, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_working_set, kinematic_horizon_20_tol1e-6, 20, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_working_set, kinematic_horizon_50_tol1e-6, 50, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_newton, kinematic_horizon_10_tol1e-8_rho0, 10, 1e-8, 0.0)->Iterations(400);
BENCHMARK_CAPTURE(horizon_newton, kinematic_horizon_10_tol1e-8_rho10, 10, 1e-8, 10.0)->Iterations(400);
BENCHMARK_CAPTURE(horizon_newton, kinematic_horizon_10_tol1e-6_rho10, 10, 1e-6, 10.0)->Iterations(400);
BENCHMARK_CAPTURE(riccati_pass, stages_10, 10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(riccati_pass, stages_20, 20)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(riccati_pass, stages_50, 50)->Unit(benchmark::kMicrosecond);
// clang-format on

}  // namespace
}  // namespace holotrack::bench
BENCHMARK_MAIN();
