#include "support/loop_timing.hpp"

#include "support/step_timing.hpp"

namespace holotrack::bench {

void time_loop_steps(benchmark::State& state, control::Controller& controller, const std::vector<LoopState>& states,
                     std::size_t expected_steps) {
  control::Command cmd(static_cast<int>(states.front().theta.size()));
  StepTimer timer(expected_steps);
  std::size_t k = 0;
  long iterations = 0, solved = 0, steps = 0;
  for (auto _ : state) {
    const LoopState& s = states[k];
    timer.time([&] { controller.step(s.theta, s.t_s, s.u_prev, cmd); });
    benchmark::DoNotOptimize(cmd.u.data());
    benchmark::ClobberMemory();
    iterations += cmd.info.iterations;
    solved += cmd.info.status == control::StepStatus::Solved;
    ++steps;
    k = (k + 1) % states.size();
    if (k == 0) controller.reset();
  }
  timer.report(state);
  state.counters["iterations"] = double(iterations) / double(steps);
  state.counters["solved_fraction"] = double(solved) / double(steps);
}

}  // namespace holotrack::bench
