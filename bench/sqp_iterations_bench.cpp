// Iterations of the own SQP per control step on the thesis 4.5 problem (alpha = 0.9, epsilon = 0.5 rad/s,
// T = 0.05 s), in real closed loops of 40 s (800 steps, ideal plant theta += u T) run by a harness that
// does what SqpController::step does (bounds, solve, command guard) with every solver knob exposed:
//   histogram   iterations per step as counters it_1 .. it_9 and it_10+ (fractions of the steps);
//   warm start  warm (defaults: BFGS kept across steps, start at u_prev, QP active-set warm start) against
//               extrapolated (the start 3 u_1 - 3 u_2 + u_3 of the last three commands, clipped into the bounds:
//               the rule the one-step SQP used to have, measured for docs/methods.md), qp_cold (DenseQp without
//               the previous active set) and cold (B reset before every step);
//   budget      max_iterations = 1, 2, 3 and time_budget_us = 3, 6: statuses as fractions, the worst
//               equality violation of the returned command when the budget was hit, and the fraction of such
//               steps whose returned command is the best evaluated point (feasible, i.e. |c| <= tolerance,
//               before infeasible; then the lower objective, else the lower violation).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/solvers/sqp.hpp"
#include "support/step_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

constexpr int kSteps = 800;

// Every point the solver evaluates, for the best-iterate check.
class Recording final : public solvers::SmoothProblem {
 public:
  explicit Recording(solvers::SmoothProblem& inner) : inner_(inner) {}
  int variables() const override { return inner_.variables(); }
  int equalities() const override { return inner_.equalities(); }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                  Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) override {
    const double f = inner_.evaluate(x, grad, c, jacobian);
    if (recording && count < kMax) {
      points[count] = x;
      values[count] = f;
      violations[count] = c.lpNorm<Eigen::Infinity>();
      ++count;
    }
    return f;
  }
  static constexpr int kMax = 128;
  bool recording = false;
  int count = 0;
  Eigen::VectorXd points[kMax];
  double values[kMax] = {}, violations[kMax] = {};

 private:
  solvers::SmoothProblem& inner_;
};

struct Variant {
  double tolerance = 1e-10;
  bool extrapolate = false, qp_warm = true, reset_each_step = false;
  int max_iterations = 100;
  double budget_us = 0.0;
};

void closed_loop(benchmark::State& state, Variant v) {
  const auto problem = thesis_4_5_problem();
  control::SqpSettings settings;
  settings.alpha = 0.9;
  settings.epsilon_radps = 0.5;
  settings.tolerance = v.tolerance;
  control::HorizonProblem nlp(problem, settings);
  Recording recording(nlp);
  const bool budgeted = v.max_iterations < 100 || v.budget_us > 0.0;
  recording.recording = budgeted;
  const int n = problem.dof();
  solvers::SqpSolverSettings ss;
  ss.tolerance = v.tolerance;
  ss.max_iterations = v.max_iterations;
  ss.time_budget_us = v.budget_us;
  ss.qp_warm_start = v.qp_warm;
  solvers::SqpSolver solver(n, nlp.equalities(), ss);
  Eigen::VectorXd theta0(n), theta(n), u = Eigen::VectorXd::Zero(n), lower(n), upper(n);
  Eigen::VectorXd history[3] = {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  theta0 << std::numbers::pi / 6, -std::numbers::pi / 6, std::numbers::pi / 3, std::numbers::pi / 4,
      -std::numbers::pi / 3, std::numbers::pi / 4, 0.0;  // Table 4.2
  theta = theta0;
  StepTimer timer;
  long steps = 0, total_iterations = 0, histogram[11] = {};
  long statuses[5] = {}, budget_hit = 0, best = 0;
  double worst_budget_violation = 0.0;
  int k = 0;
  for (auto _ : state) {
    if (k == kSteps) {  // a new run
      k = 0;
      theta = theta0;
      u.setZero();
      solver.reset_hessian();
    }
    if (v.reset_each_step) solver.reset_hessian();
    recording.count = 0;
    solvers::SqpResult r;
    timer.time([&] {
      nlp.set_step(theta, k * problem.period_s, u, lower, upper);
      if (v.extrapolate && k >= 3)
        u = (3.0 * history[0] - 3.0 * history[1] + history[2]).cwiseMax(lower).cwiseMin(upper);
      r = solver.solve(recording, lower, upper, u);
      history[2].swap(history[1]);
      history[1].swap(history[0]);
      history[0] = u;
      control::guard_command(problem.robot->limits(), theta, problem.period_s, u);
    });
    ++steps;
    total_iterations += r.iterations;
    ++histogram[std::min(r.iterations, 10)];
    ++statuses[static_cast<int>(r.status)];
    if (budgeted && (r.status == solvers::SqpStatus::MaxIterations || r.status == solvers::SqpStatus::TimeLimit)) {
      ++budget_hit;
      worst_budget_violation = std::max(worst_budget_violation, r.constraint_violation);
      // The best evaluated point by the solver's rule; the returned command must be it (or as good).
      int arg = 0;
      for (int i = 1; i < recording.count; ++i) {
        const double vi = std::max(recording.violations[i], v.tolerance),
                     va = std::max(recording.violations[arg], v.tolerance);
        if (vi < va || (vi == va && recording.values[i] < recording.values[arg])) arg = i;
      }
      const double v_best = std::max(recording.violations[arg], v.tolerance);
      const double v_ret = std::max(r.constraint_violation, v.tolerance);
      best += v_ret < v_best || (v_ret == v_best && r.objective <= recording.values[arg]);
    }
    theta += u * problem.period_s;
    ++k;
  }
  timer.report(state);
  state.counters["iterations"] = double(total_iterations) / double(steps);
  for (int i = 1; i <= 10; ++i) {
    if (histogram[i] == 0) continue;
    state.counters[i < 10 ? "it_" + std::to_string(i) : std::string("it_10+")] = double(histogram[i]) / double(steps);
  }
  const char* names[5] = {"converged", "infeasible", "max_iterations", "time_limit", "failed"};
  for (int i = 0; i < 5; ++i)
    if (statuses[i] > 0) state.counters[names[i]] = double(statuses[i]) / double(steps);
  if (budget_hit > 0) {
    state.counters["budget_worst_violation"] = worst_budget_violation;
    state.counters["budget_best_fraction"] = double(best) / double(budget_hit);
  }
}

void register_all() {
  auto add = [](const std::string& name, Variant v) {
    benchmark::RegisterBenchmark(("sqp_loop/" + name).c_str(), closed_loop, v)
        ->Iterations(4 * kSteps)
        ->Unit(benchmark::kMicrosecond);
  };
  for (double tol : {1e-10, 1e-6}) {
    const std::string t = tol < 1e-8 ? "_tol1e-10" : "_tol1e-6";
    Variant warm;
    warm.tolerance = tol;
    add("warm" + t, warm);
    Variant extrapolated = warm;
    extrapolated.extrapolate = true;
    add("extrapolated" + t, extrapolated);
    Variant qp_cold = warm;
    qp_cold.qp_warm = false;
    add("qp_cold" + t, qp_cold);
    Variant cold = warm;
    cold.reset_each_step = true;
    add("cold" + t, cold);
  }
  for (int max_iterations : {1, 2, 3}) {
    Variant v;
    v.max_iterations = max_iterations;
    add("max_iterations_" + std::to_string(max_iterations), v);
  }
  for (double budget : {3.0, 6.0}) {
    Variant v;
    v.budget_us = budget;
    add("time_budget_" + std::to_string(static_cast<int>(budget)) + "us", v);
  }
}

}  // namespace
}  // namespace holotrack::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  holotrack::bench::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
