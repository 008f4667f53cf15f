// One control step of KC (thesis 3.1) and QP (thesis 3.2) on the thesis 4.5 problem (Baxter, b = 4,
// D = [1 0 0 0 0 0], T = 0.05 s), at the 800 states of a real 40 s closed loop of the same controller in
// the ideal plant (theta += u T). KC: k_b = 0, k_r = 10 (a thesis 4.5 setting); QP: alpha_b = alpha_r = 1
// with the thesis' finite differences (eqs 3.25-3.26, delta = 0.01) and with the exact gradient.
// Each benchmark cycles through the recorded states; 20 repetitions report mean, median and p99 of the
// repetition means (ComputeStatistics), and counters give the distribution of single steps
// (median_us, p99_us, max_us) and the mean solver iterations.
//   /work/build-ctl/bench/controllers_bench --benchmark_min_time=0.2
// To add a method: a configure_* function and one BENCHMARK_CAPTURE line.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "holotrack/control/method.hpp"
#include "support/loop_timing.hpp"
#include "support/step_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

control::MethodSpec kc_thesis() {
  control::MethodSpec m;
  m.label = "kc";
  m.kind = control::MethodKind::Kc;
  m.kc.k_b = 0.0;
  m.kc.k_r = 10.0;
  return m;
}

control::MethodSpec qp_thesis(control::QpDerivatives derivatives) {
  control::MethodSpec m;
  m.label = "qp";
  m.kind = control::MethodKind::Qp;
  m.qp.alpha_b = 1.0;
  m.qp.alpha_r = 1.0;
  m.qp.derivatives = derivatives;
  return m;
}

void controller_step(benchmark::State& state, const control::MethodSpec& method) {
  const auto problem = thesis_4_5_problem(0.05);
  auto recorder = control::make_controller(problem, method);
  const auto states = record_states(*recorder, problem, 800);  // 40 s of eq 4.9
  auto controller = control::make_controller(problem, method);
  time_loop_steps(state, *controller, states, 1 << 20);
}

BENCHMARK_CAPTURE(controller_step, kc_kr10, kc_thesis())
    ->Repetitions(20)
    ->ComputeStatistics("p99", p99)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(controller_step, qp_finite_differences, qp_thesis(control::QpDerivatives::FiniteDifference))
    ->Repetitions(20)
    ->ComputeStatistics("p99", p99)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(controller_step, qp_exact_gradient, qp_thesis(control::QpDerivatives::Exact))
    ->Repetitions(20)
    ->ComputeStatistics("p99", p99)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace holotrack::bench

BENCHMARK_MAIN();
