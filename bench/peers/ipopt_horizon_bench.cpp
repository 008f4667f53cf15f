// The receding-horizon program at N = 10 (examples/horizon_scleronomic.yaml: thesis 4.5 with alpha = 0.9, trust box
// epsilon = 0.1 rad/s, smoothing 0.01) solved by holotrack's SQP and by Ipopt on the same states, in one run: the
// 400 states of a 20 s closed loop on the example's kinematic plant (horizon_bench's kinematic_* states). Both take
// the same exact first derivatives (control::HorizonProblem), both start each state from their own previous plan
// shifted by one stage (the first state from u_prev at every stage), both stop at tolerance 1e-8; Ipopt keeps a
// limited-memory Hessian and is warm-started with its previous multipliers. Per-step median_us / p99_us, and per
// solver the mean objective, the largest constraint violation and the steps not converged.
//   build/bench/ipopt_horizon_bench
#include <benchmark/benchmark.h>

#include <coin/IpIpoptApplication.hpp>

#include <algorithm>

#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/solvers/sqp.hpp"
#include "peers/ipopt_program.hpp"
#include "support/step_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

constexpr int kHorizon = 10;
constexpr double kTolerance = 1e-8;

std::vector<LoopState> kinematic_states(const task::TrackingProblem& problem, const control::MethodSpec& method) {
  auto recorder = control::make_controller(problem, method);
  return record_horizon_example_plant_states(*recorder, problem, 400);
}

// One solver's pass over the states: set the step, start from the shifted previous plan, solve (timed).
struct Outcome {
  double objective_sum = 0.0, worst_violation = 0.0;
  int steps = 0, not_converged = 0, iterations = 0;
  void add(double objective, double violation, bool converged, int solver_iterations) {
    objective_sum += objective;
    iterations += solver_iterations;
    worst_violation = std::max(worst_violation, violation);
    ++steps;
    not_converged += converged ? 0 : 1;
  }
  void report(benchmark::State& state) const {
    state.counters["mean_objective"] = objective_sum / std::max(steps, 1);
    state.counters["max_violation"] = worst_violation;
    state.counters["not_converged"] = not_converged;
    state.counters["steps"] = steps;
    state.counters["mean_iterations"] = double(iterations) / std::max(steps, 1);
  }
};

// holotrack's objective at each state of its first pass, for Ipopt's benchmark (registered after it) to compare
// state for state.
std::vector<double>& holotrack_objectives() {
  static std::vector<double> objectives;
  return objectives;
}

void start_from_plan(bool first, const LoopState& s, int n, Eigen::VectorXd& x) {
  if (first) {
    for (int k = 0; k < kHorizon; ++k) x.segment(k * n, n) = s.u_prev;
  } else {
    for (int k = 0; k + 1 < kHorizon; ++k) x.segment(k * n, n) = x.segment((k + 1) * n, n);
  }
}

void own_sqp(benchmark::State& state) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto method = horizon_example_method(kHorizon, kTolerance);
  const auto states = kinematic_states(problem, method);
  control::HorizonProblem nlp(problem, method.sqp);
  solvers::SqpSolverSettings settings;
  settings.tolerance = kTolerance;
  settings.max_iterations = method.sqp.max_iterations;
  settings.initial_hessian = method.sqp.horizon_metric;
  solvers::SqpSolver solver(nlp.variables(), nlp.equalities(), settings, nlp.inequalities(), nlp.rows());
  solver.set_initial_hessian(nlp.quadratic_hessian());
  const int n = nlp.dof();
  Eigen::VectorXd lower(nlp.variables()), upper(nlp.variables()), x(nlp.variables());
  StepTimer timer;
  Outcome outcome;
  std::size_t k = 0;
  for (auto _ : state) {
    const LoopState& s = states[k % states.size()];
    const bool first = k % states.size() == 0;
    nlp.set_step(s.theta, s.t_s, s.u_prev, lower, upper);
    start_from_plan(first, s, n, x);
    if (first)
      solver.reset_hessian();
    else
      solver.shift_hessian(n);
    x = x.cwiseMax(lower).cwiseMin(upper);
    solvers::SqpResult r;
    timer.time([&] { r = solver.solve(nlp, lower, upper, x); });
    if (k < states.size()) {
      outcome.add(r.objective, r.constraint_violation, r.status == solvers::SqpStatus::Converged, r.iterations);
      if (holotrack_objectives().size() == k) holotrack_objectives().push_back(r.objective);
    }
    ++k;
  }
  timer.report(state);
  outcome.report(state);
}

void ipopt(benchmark::State& state) {
  const auto problem = thesis_4_5_problem(0.05);
  const auto method = horizon_example_method(kHorizon, kTolerance);
  const auto states = kinematic_states(problem, method);
  control::HorizonProblem nlp(problem, method.sqp);
  Ipopt::SmartPtr<IpoptProgram> program = new IpoptProgram(nlp);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", kTolerance);
  app->Options()->SetNumericValue("constr_viol_tol", kTolerance);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("max_iter", 200);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  // A warm start in the interior-point sense: the previous multipliers, a small barrier and small pushes off the
  // bounds (Ipopt's documented warm-start options).
  app->Options()->SetStringValue("warm_start_init_point", "yes");
  app->Options()->SetNumericValue("mu_init", 1e-6);
  app->Options()->SetNumericValue("warm_start_bound_push", 1e-9);
  app->Options()->SetNumericValue("warm_start_mult_bound_push", 1e-9);
  app->Options()->SetNumericValue("warm_start_slack_bound_push", 1e-9);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    state.SkipWithError("Ipopt did not initialise");
    return;
  }
  const int n = nlp.dof();
  Eigen::VectorXd lower(nlp.variables()), upper(nlp.variables());
  StepTimer timer;
  Outcome outcome;
  double difference_sum = 0.0, difference_max = 0.0;  // Ipopt's objective minus holotrack's, same state
  int compared = 0, ipopt_lower = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    const LoopState& s = states[k % states.size()];
    const bool first = k % states.size() == 0;
    nlp.set_step(s.theta, s.t_s, s.u_prev, lower, upper);
    program->set_bounds(lower, upper);
    if (!first) program->start() = program->solution();
    start_from_plan(first, s, n, program->start());
    program->start() = program->start().cwiseMax(lower).cwiseMin(upper);
    Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
    timer.time([&] { status = app->OptimizeTNLP(program); });
    const bool converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    if (k < states.size()) {
      outcome.add(program->objective(), program->constraint_violation(), converged, program->iterations());
      if (k < holotrack_objectives().size()) {
        const double difference = program->objective() - holotrack_objectives()[k];
        difference_sum += difference;
        difference_max = std::max(difference_max, difference);
        ipopt_lower += difference < -1e-9 ? 1 : 0;
        ++compared;
      }
    }
    ++k;
  }
  timer.report(state);
  outcome.report(state);
  state.counters["objective_minus_holotrack_mean"] = difference_sum / std::max(compared, 1);
  state.counters["objective_minus_holotrack_max"] = difference_max;
  state.counters["states_ipopt_lower_by_1e-9"] = ipopt_lower;
}

// One pass over the first 100 states each (Ipopt takes ~0.2 s of CPU a state), so the objectives compare state for
// state; then holotrack's SQP over many passes of all 400 for its timing alone.
BENCHMARK(own_sqp)->Name("horizon_10_tol1e-8/holotrack_sqp")->Iterations(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(ipopt)->Name("horizon_10_tol1e-8/ipopt_limited_memory")->Iterations(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(own_sqp)->Name("horizon_10_tol1e-8/holotrack_sqp_all_states")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace holotrack::bench
BENCHMARK_MAIN();
