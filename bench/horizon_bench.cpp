// One step of the SQP (control/sqp_control.hpp) at horizons N = 1, 5, 10, 20 on the thesis 4.5 problem (Baxter, b = 4,
// alpha = 0.9, T = 0.05 s) with the trust box epsilon = 0.1 rad/s and smoothing weight 0.01 (examples/
// horizon_scleronomic.yaml), at N = 5, 10, 20 and tolerances 1e-10 (default) and 1e-6, beside the one-step SQP of
// eq 3.83 at the same epsilon. Each benchmark cycles through the 400 states of a real 20 s closed loop of the same
// controller (ideal plant), so the warm start by shifting sees the states it would see in the loop; per-step median_us
// / p99_us from StepTimer. The kinematic_* cases cycle the states of the same loop on the example's kinematic plant (10
// Hz velocity loop, 10 ms latency, 14-bit encoders): the measured angles are not where the plan put them, so the
// shifted start misses the equalities by ~1e-4 m and a step takes more SQP iterations.
// horizon_floor: on the kinematic states at N = 10 and 20, the least work of any SQP with exact first derivatives
// (docs/performance.md, "The floor of a step"): the program evaluated at the controller's own warm start (its plan of
// the state before, shifted), one QP subproblem there (B = mu I + the constant Hessian through its inverse factor,
// the rows and bounds of the step) and the program evaluated at the QP's point, which a solver must see before it
// may stop. No warm start meets the new state's equalities (counter start_feasible_fraction).
//   build/bench/horizon_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <chrono>

#include "holotrack/control/method.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/solvers/dense_qp.hpp"
#include "holotrack/solvers/lower_inverse_factor.hpp"
#include "support/loop_timing.hpp"
#include "support/step_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

std::vector<LoopState> loop_states(const task::TrackingProblem& problem, const control::MethodSpec& method,
                                   bool kinematic) {
  auto recorder = control::make_controller(problem, method);
  return kinematic ? record_horizon_example_plant_states(*recorder, problem, 400)
                   : record_states(*recorder, problem, 400);
}

void horizon_step(benchmark::State& state, int horizon, double tolerance, bool kinematic = false, double metric = 1.0) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto method = horizon_example_method(horizon, tolerance, metric);
  const auto states = loop_states(problem, method, kinematic);
  auto controller = control::make_controller(problem, method);
  time_loop_steps(state, *controller, states, 1 << 18);
}

// Two evaluations and one QP subproblem per state (header). The warm starts are the plans a controller stepped
// through the same states left, shifted by one stage (its last stage repeated), as SqpController starts.
void horizon_floor(benchmark::State& state, int horizon, double tolerance) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto method = horizon_example_method(horizon, tolerance);
  const auto states = loop_states(problem, method, true);
  control::SqpController sqp(problem, method.sqp);
  const int n = problem.dof(), nu = horizon * n;
  std::vector<Eigen::VectorXd> starts(states.size(), Eigen::VectorXd(nu));
  control::Command cmd(n);
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (k == 0)
      starts[k] = states[k].u_prev.replicate(horizon, 1);
    else
      starts[k] << sqp.plan().tail(nu - n), sqp.plan().tail(n);
    sqp.step(states[k].theta, states[k].t_s, states[k].u_prev, cmd);
  }
  control::HorizonProblem nlp(problem, method.sqp);
  const int m = nlp.equalities(), r = nlp.rows(), p = nlp.inequalities();
  solvers::DenseQp qp(nu, m, r + p);
  qp.settings().check_finite = false;
  qp.settings().compute_residuals = false;
  Eigen::MatrixXd B = method.sqp.horizon_metric * Eigen::MatrixXd::Identity(nu, nu), jac(m, nu), hjac(p, nu);
  nlp.add_constant_hessian(B);
  solvers::LowerInverseFactor factor(nu);
  factor.factorise(B);
  Eigen::VectorXd lower(nu), upper(nu), u(nu), grad(nu), c(m), h(p), neg_c(m), d(nu), d_lower(nu), d_upper(nu);
  Eigen::VectorXd row_x(r), row_lower(r), row_upper(r);
  StepTimer timer;
  std::size_t k = 0;
  long start_feasible = 0, steps = 0;
  double qp_us = 0.0;
  for (auto _ : state) {
    const LoopState& s = states[k];
    timer.time([&] {
      nlp.set_step(s.theta, s.t_s, s.u_prev, lower, upper);
      u = starts[k].cwiseMax(lower).cwiseMin(upper);
      double f = nlp.evaluate_all(u, grad, c, jac, h, hjac);
      start_feasible += c.lpNorm<Eigen::Infinity>() <= tolerance;
      neg_c = -c;
      d_lower = lower - u;
      d_upper = upper - u;
      row_x.noalias() = nlp.row_matrix() * u;
      row_lower = nlp.row_lower() - row_x;
      row_upper = nlp.row_upper() - row_x;
      const auto qp_start = std::chrono::steady_clock::now();
      qp.solve_with_inverse_factor(factor.matrix(), B, grad, jac, neg_c, nlp.row_matrix(), row_lower, row_upper,
                                   d_lower, d_upper, d);
      qp_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - qp_start).count();
      u += d;
      f += nlp.evaluate_all(u, grad, c, jac, h, hjac);
      benchmark::DoNotOptimize(f);
    });
    benchmark::DoNotOptimize(u.data());
    ++steps;
    k = (k + 1) % states.size();
  }
  timer.report(state);
  state.counters["start_feasible_fraction"] = double(start_feasible) / double(steps);
  state.counters["qp_mean_us"] = qp_us / double(steps);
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
// The starting Hessian mu I of the horizon before the merge (horizon_metric 1e-3), for docs/methods.md's choice.
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_10_tol1e-6_metric1e-3, 10, 1e-6, true, 1e-3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_step, kinematic_horizon_20_tol1e-6_metric1e-3, 20, 1e-6, true, 1e-3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_floor, kinematic_horizon_10_tol1e-6, 10, 1e-6)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_floor, kinematic_horizon_10_tol1e-8, 10, 1e-8)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(horizon_floor, kinematic_horizon_20_tol1e-6, 20, 1e-6)->Unit(benchmark::kMicrosecond);
// clang-format on

}  // namespace
}  // namespace holotrack::bench
BENCHMARK_MAIN();
