// One SQP step (thesis 3.3.5) on the thesis 4.5 problem (alpha = 0.9, epsilon = 0.5 rad/s, T = 0.05 s)
// at the 800 states of a real 40 s closed loop, at tolerances 1e-6 and 1e-10:
//   sqp_step   the whole controller step (SqpController at N = 1: bounds, solve, guard, residuals), own backend
//              against NLopt's SLSQP, both with exact gradients;
//   sqp_solve  the solve alone on the same program (HorizonProblem, N = 1), for the peers: own SQP, NLopt SLSQP
//              with exact gradients as the backend runs it (xtol_rel = tolerance, ftol off), NLopt SLSQP with
//              exact gradients stopping on ftol_abs = tolerance (nlopt_ftol: the configuration a user would pick),
//              and NLopt SLSQP (and own SQP) with central-difference gradients (solvers::FiniteDifferenceProblem),
//              which is how the thesis ran pyOpt's SLSQP.
//   sqp_floor  the least work of any SQP with exact first derivatives on these states (support/step_floor.hpp;
//              docs/performance.md, "The floor of a step"): two evaluations of the program and one QP subproblem.
//   sqp_newton the iterations an SQP with the exact Hessian takes on these states (support/newton_bound.hpp).
//   build/bench/sqp_bench --benchmark_filter=sqp_solve
// Each pass over the 800 states starts from a reset controller, so every pass replays the recorded loop
// exactly (warm starts included); 10 passes give 8000 timed steps.
#include <benchmark/benchmark.h>

#include "holotrack/control/sqp_control.hpp"
#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/solvers/finite_difference_problem.hpp"
#include "support/newton_bound.hpp"
#include "support/step_floor.hpp"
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

// The floor of a step (header) on the states of sqp_solve, from the controller's warm starts (at N = 1: u_prev).
void sqp_floor(benchmark::State& state, double tolerance) {
  const auto problem = thesis_4_5_problem();
  const auto& states = recorded_states(tolerance);
  const control::SqpSettings settings = thesis_settings(tolerance);
  time_step_floor(state, problem, settings, states, controller_warm_starts(problem, settings, states));
}

// The iterations of an SQP with the exact Hessian on the same states from the same warm starts
// (support/newton_bound.hpp), beside the controller's: one pass over the 800 states, not timed.
void sqp_newton(benchmark::State& state, double tolerance, double rho) {
  const auto problem = thesis_4_5_problem();
  const auto& states = recorded_states(tolerance);
  const control::SqpSettings settings = thesis_settings(tolerance);
  count_newton_iterations(state, problem, settings, states, controller_warm_starts(problem, settings, states), rho);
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
BENCHMARK_CAPTURE(sqp_newton, exact_hessian_tol1e-10_rho0, 1e-10, 0.0)->Iterations(800);
BENCHMARK_CAPTURE(sqp_newton, exact_hessian_tol1e-10_rho10, 1e-10, 10.0)->Iterations(800);
// clang-format on

}  // namespace
}  // namespace holotrack::bench

BENCHMARK_MAIN();
