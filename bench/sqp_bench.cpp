// One SQP step (thesis 3.3.5) on the thesis 4.5 problem (alpha = 0.9, epsilon = 0.5 rad/s, T = 0.05 s)
// at the 800 states of a real 40 s closed loop, at tolerances 1e-6 and 1e-10:
//   sqp_step   the whole controller step (SqpController at N = 1: bounds, solve, guard, residuals), own backend
//              against NLopt's SLSQP, both with exact gradients;
//   sqp_solve  the solve alone on the same program (HorizonProblem, N = 1), for the peers: own SQP, NLopt SLSQP
//              with exact gradients as the backend runs it (xtol_rel = tolerance, ftol off), NLopt SLSQP with
//              exact gradients stopping on ftol_abs = tolerance (nlopt_ftol: the configuration a user would pick),
//              and NLopt SLSQP (and own SQP) with central-difference gradients (solvers::FiniteDifferenceProblem),
//              which is how the thesis ran pyOpt's SLSQP.
//   sqp_floor  the least work of any SQP with exact first derivatives on these states (docs/performance.md, "The
//              floor of an N = 1 step"): the program evaluated at the warm start, one QP subproblem there, and the
//              program evaluated at the QP's point to see whether it is a KKT point. The warm start never meets a
//              new state's equalities to 1e-10 (counter start_feasible_fraction), so no solver confirms a solution
//              with fewer than two evaluations.
//   build/bench/sqp_bench --benchmark_filter=sqp_solve
// Each pass over the 800 states starts from a reset controller, so every pass replays the recorded loop
// exactly (warm starts included); 10 passes give 8000 timed steps.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "holotrack/control/sqp_control.hpp"
#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/solvers/dense_qp.hpp"
#include "holotrack/solvers/finite_difference_problem.hpp"
#include "support/step_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

control::SqpSettings thesis_settings(double tolerance) {
  control::SqpSettings settings;
  settings.alpha = 0.9;
  settings.epsilon_radps = 0.5;
  settings.tolerance = tolerance;
  return settings;
}

const std::vector<LoopState>& recorded_states(double tolerance) {
  static std::vector<LoopState> states_6, states_10;
  auto& states = tolerance < 1e-8 ? states_10 : states_6;
  if (states.empty()) {
    const auto problem = thesis_4_5_problem();
    control::SqpController recorder(problem, thesis_settings(tolerance));
    states = record_states(recorder, problem, 800);
  }
  return states;
}

void sqp_step(benchmark::State& state, control::SqpBackend backend, double tolerance) {
  const auto problem = thesis_4_5_problem();
  const auto& states = recorded_states(tolerance);
  control::SqpSettings settings = thesis_settings(tolerance);
  settings.backend = backend;
  control::SqpController sqp(problem, settings);
  control::Command cmd(problem.dof());
  StepTimer timer;
  std::size_t k = 0;
  long iterations = 0, solved = 0, steps = 0;
  for (auto _ : state) {
    const LoopState& s = states[k];
    if (k == 0) sqp.reset();
    timer.time([&] { sqp.step(s.theta, s.t_s, s.u_prev, cmd); });
    benchmark::DoNotOptimize(cmd.u.data());
    iterations += cmd.info.iterations;
    solved += cmd.info.status == control::StepStatus::Solved;
    ++steps;
    k = (k + 1) % states.size();
  }
  timer.report(state);
  state.counters["iterations"] = double(iterations) / double(steps);
  state.counters["solved_fraction"] = double(solved) / double(steps);
}

enum class Peer { Own, Nlopt, NloptFtol, NloptFd, OwnFd };

void sqp_solve(benchmark::State& state, Peer peer, double tolerance) {
  const auto problem = thesis_4_5_problem();
  const auto& states = recorded_states(tolerance);
  const control::SqpSettings settings = thesis_settings(tolerance);
  control::HorizonProblem nlp(problem, settings);
  solvers::FiniteDifferenceProblem fd(nlp);
  const bool differenced = peer == Peer::NloptFd || peer == Peer::OwnFd;
  solvers::SmoothProblem& target = differenced ? static_cast<solvers::SmoothProblem&>(fd) : nlp;
  const int n = problem.dof();
  solvers::SqpSolverSettings own_settings;
  own_settings.tolerance = tolerance;
  solvers::SqpSolver own(n, nlp.equalities(), own_settings);
  solvers::NloptSlsqp slsqp(n, nlp.equalities(), tolerance, 2000);  // as SqpController: 20 x max_iterations
  if (peer == Peer::NloptFtol) slsqp.stop_on_objective_change(tolerance);
  const bool use_own = peer == Peer::Own || peer == Peer::OwnFd;
  Eigen::VectorXd lower(n), upper(n), u(n);
  StepTimer timer;
  std::size_t k = 0;
  long evaluations = 0, converged = 0, steps = 0;
  const long inner_before = fd.inner_evaluations();
  for (auto _ : state) {
    const LoopState& s = states[k];
    if (k == 0) own.reset_hessian();
    timer.time([&] {
      u = s.u_prev;
      nlp.set_step(s.theta, s.t_s, u, lower, upper);
      const solvers::SqpResult r = use_own ? own.solve(target, lower, upper, u) : slsqp.solve(target, lower, upper, u);
      converged += r.status == solvers::SqpStatus::Converged;
      evaluations += use_own ? r.evaluations : r.iterations;  // NLopt reports its evaluations as iterations
    });
    benchmark::DoNotOptimize(u.data());
    ++steps;
    k = (k + 1) % states.size();
  }
  timer.report(state);
  state.counters["evaluations"] = double(evaluations) / double(steps);
  state.counters["problem_evaluations"] =
      differenced ? double(fd.inner_evaluations() - inner_before) / double(steps) : double(evaluations) / double(steps);
  state.counters["converged_fraction"] = double(converged) / double(steps);
}

// Two evaluations and one QP subproblem (header) on each state, timed like sqp_solve. The QP is the own solver's
// (DenseQp on B = I + the constant Hessian, the equalities linearised, the bounds); its point is evaluated whatever
// it is, as every SQP must before it may stop.
void sqp_floor(benchmark::State& state, double tolerance) {
  const auto problem = thesis_4_5_problem();
  const auto& states = recorded_states(tolerance);
  control::HorizonProblem nlp(problem, thesis_settings(tolerance));
  const int n = problem.dof(), m = nlp.equalities();
  solvers::DenseQp qp(n, m, 0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Identity(n, n), jac(m, n), no_rows(0, n);
  nlp.add_constant_hessian(B);
  Eigen::VectorXd lower(n), upper(n), u(n), grad(n), c(m), neg_c(m), d(n), d_lower(n), d_upper(n), no_sides(0);
  StepTimer timer;
  std::size_t k = 0;
  long start_feasible = 0, steps = 0;
  double qp_us = 0.0;
  std::vector<double> start_violation(states.size(), 0.0), first_step(states.size(), 0.0);
  for (auto _ : state) {
    const LoopState& s = states[k];
    timer.time([&] {
      nlp.set_step(s.theta, s.t_s, s.u_prev, lower, upper);
      u = s.u_prev.cwiseMax(lower).cwiseMin(upper);
      double f = nlp.evaluate(u, grad, c, jac);
      start_feasible += c.lpNorm<Eigen::Infinity>() <= tolerance;
      start_violation[k] = c.lpNorm<Eigen::Infinity>();
      neg_c = -c;
      d_lower = lower - u;
      d_upper = upper - u;
      const auto qp_start = std::chrono::steady_clock::now();
      qp.solve(B, grad, jac, neg_c, no_rows, no_sides, no_sides, d_lower, d_upper, d);
      qp_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - qp_start).count();
      first_step[k] = d.lpNorm<Eigen::Infinity>();
      u += d;
      f += nlp.evaluate(u, grad, c, jac);
      benchmark::DoNotOptimize(f);
    });
    benchmark::DoNotOptimize(u.data());
    ++steps;
    k = (k + 1) % states.size();
  }
  timer.report(state);
  state.counters["start_feasible_fraction"] = double(start_feasible) / double(steps);
  state.counters["qp_mean_us"] = qp_us / double(steps);
  // |c|_inf at the warm start and |d|_inf of the first QP step (rad/s): how far the start is from the new solution.
  const auto median = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  state.counters["start_violation_median"] = median(start_violation);
  state.counters["first_step_median"] = median(first_step);
  state.counters["first_step_min"] = first_step.front();
}

// The names are benchmark names (tol1e-10), not expressions for clang-format to space out.
// clang-format off
BENCHMARK_CAPTURE(sqp_step, own_tol1e-10, control::SqpBackend::Own, 1e-10)
    ->Iterations(8000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_step, nlopt_tol1e-10, control::SqpBackend::NloptSlsqp, 1e-10)
    ->Iterations(8000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_step, own_tol1e-6, control::SqpBackend::Own, 1e-6)
    ->Iterations(8000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_step, nlopt_tol1e-6, control::SqpBackend::NloptSlsqp, 1e-6)
    ->Iterations(8000)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(sqp_solve, own_tol1e-10, Peer::Own, 1e-10)->Iterations(8000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, nlopt_tol1e-10, Peer::Nlopt, 1e-10)->Iterations(8000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, nlopt_ftol_tol1e-10, Peer::NloptFtol, 1e-10)
    ->Iterations(8000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, nlopt_fd_tol1e-10, Peer::NloptFd, 1e-10)
    ->Iterations(1600)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, own_fd_tol1e-10, Peer::OwnFd, 1e-10)->Iterations(1600)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, own_tol1e-6, Peer::Own, 1e-6)->Iterations(8000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, nlopt_tol1e-6, Peer::Nlopt, 1e-6)->Iterations(8000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, nlopt_ftol_tol1e-6, Peer::NloptFtol, 1e-6)
    ->Iterations(8000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, nlopt_fd_tol1e-6, Peer::NloptFd, 1e-6)->Iterations(1600)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_solve, own_fd_tol1e-6, Peer::OwnFd, 1e-6)->Iterations(1600)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_floor, two_evaluations_one_qp_tol1e-10, 1e-10)->Iterations(8000)->Unit(benchmark::kMicrosecond);
// clang-format on

}  // namespace
}  // namespace holotrack::bench

BENCHMARK_MAIN();
