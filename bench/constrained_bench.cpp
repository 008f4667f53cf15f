// The constrained Jacobian (manipulability::ConstrainedJacobian) of the thesis 4.5 problem (Baxter, b = 4,
// D = [1 0 0 0 0 0], position-only): w_b and w_r alone and with their exact gradients, at the 800 joint
// configurations of a 40 s closed loop of the own SQP. Forward kinematics is timed apart (fk_only) and included
// in the others, as every controller pays it. Uses only compute(kin, bool), so the same file times older builds.
#include <benchmark/benchmark.h>

#include "holotrack/control/sqp_control.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "support/step_timing.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {
namespace {

const std::vector<LoopState>& states() {
  static const std::vector<LoopState> recorded = [] {
    const auto problem = thesis_4_5_problem();
    control::SqpSettings settings;
    settings.alpha = 0.9;
    settings.epsilon_radps = 0.5;
    control::SqpController sqp(problem, settings);
    return record_states(sqp, problem, 800);
  }();
  return recorded;
}

enum class What { FkOnly, Indexes, WithGradients };

void constrained(benchmark::State& state, What what) {
  const auto problem = thesis_4_5_problem();
  const auto& loop = states();
  kinematics::Workspace ws(*problem.robot);
  manipulability::ConstrainedJacobian cj(*problem.robot, problem.tip, problem.constraints.front(), true);
  StepTimer timer;
  std::size_t k = 0;
  double sink = 0.0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = loop[k].theta;
    timer.time([&] {
      kinematics::compute_forward(*problem.robot, q, ws);
      if (what != What::FkOnly) cj.compute(ws, what == What::WithGradients);
    });
    sink += cj.w_r() + cj.grad_w_r()[1];
    k = (k + 1) % loop.size();
  }
  benchmark::DoNotOptimize(sink);
  timer.report(state);
}

BENCHMARK_CAPTURE(constrained, fk_only, What::FkOnly)->Iterations(400000)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(constrained, w_b_w_r, What::Indexes)->Iterations(400000)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(constrained, w_b_w_r_with_gradients, What::WithGradients)
    ->Iterations(400000)
    ->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace holotrack::bench

BENCHMARK_MAIN();
