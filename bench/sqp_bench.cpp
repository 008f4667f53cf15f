// One SQP step (thesis 3.3.5) on the thesis 4.5 problem (alpha = 0.9, epsilon = 0.5 rad/s, T = 0.05 s)
// at the 800 states of a real 40 s closed loop, own backend against NLopt's SLSQP, both with exact
// gradients, at tolerances 1e-6 and 1e-10.
#include <benchmark/benchmark.h>

#include "holotrack/control/sqp_control.hpp"
#include "support/step_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

void sqp_step(benchmark::State& state, control::SqpBackend backend, double tolerance) {
  const auto problem = thesis_4_5_problem();
  control::SqpSettings settings;
  settings.alpha = 0.9;
  settings.epsilon_radps = 0.5;
  settings.tolerance = tolerance;
  control::SqpController recorder(problem, settings);
  const auto states = record_states(recorder, problem, 800);
  settings.backend = backend;
  control::SqpController sqp(problem, settings);
  control::Command cmd(problem.dof());
  StepTimer timer;
  std::size_t k = 0;
  long iterations = 0, solved = 0, steps = 0;
  for (auto _ : state) {
    const LoopState& s = states[k];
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

BENCHMARK_CAPTURE(sqp_step, own_tol1e-10, control::SqpBackend::Own, 1e-10)->Iterations(8000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_step, nlopt_tol1e-10, control::SqpBackend::NloptSlsqp, 1e-10)->Iterations(8000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_step, own_tol1e-6, control::SqpBackend::Own, 1e-6)->Iterations(8000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sqp_step, nlopt_tol1e-6, control::SqpBackend::NloptSlsqp, 1e-6)->Iterations(8000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace holotrack::bench

BENCHMARK_MAIN();
