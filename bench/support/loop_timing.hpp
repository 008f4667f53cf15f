#pragma once
// One control step timed per benchmark iteration, cycling through the states of a recorded closed loop: each pass
// over the states is a new run (the controller is reset at its end, so the warm start begins cold). Reports the
// per-step median_us / p99_us / max_us (StepTimer) and the mean iterations and solved fraction per step.
#include <benchmark/benchmark.h>

#include <vector>

#include "holotrack/control/controller.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {

void time_loop_steps(benchmark::State& state, control::Controller& controller, const std::vector<LoopState>& states,
                     std::size_t expected_steps = 1 << 18);

}  // namespace holotrack::bench
