#pragma once
// States met by real closed loops of the thesis 4.5 problem, for benchmarks that must not time only
// the start state: (theta, t, u_prev) triples recorded from an ideal-plant loop of a controller.
#include <memory>
#include <vector>

#include "holotrack/control/controller.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/sim/plant.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::bench {

struct LoopState {
  Eigen::VectorXd theta;
  double t_s;
  Eigen::VectorXd u_prev;
};

// The thesis 4.5 problem on the project's Baxter model: b = 4, 0.05 m from F_4, D = [1 0 0 0 0 0].
task::TrackingProblem thesis_4_5_problem(double period_s = 0.05);
// Runs `controller` for `steps` periods in the ideal plant from Table 4.2's start.
std::vector<LoopState> record_states(control::Controller& controller, const task::TrackingProblem& problem, int steps);
// The same in `plant` (reset to Table 4.2's start): theta is the plant's measured angles.
std::vector<LoopState> record_plant_states(control::Controller& controller, const task::TrackingProblem& problem,
                                           sim::Plant& plant, int steps);
// record_plant_states on the kinematic plant of examples/horizon_scleronomic.yaml (10 Hz velocity loop, 10 ms latency,
// 14-bit encoders) at the problem's period.
std::vector<LoopState> record_horizon_example_plant_states(control::Controller& controller,
                                                           const task::TrackingProblem& problem, int steps);
// The SQP block of examples/horizon_scleronomic.yaml (alpha = 0.9, trust box epsilon = 0.1 rad/s, smoothing weight
// 0.01 where N > 1) at horizon N, tolerance and starting Hessian mu I (horizon_metric).
control::MethodSpec horizon_example_method(int horizon, double tolerance, double horizon_metric = 1.0);
// The states (theta, t, u_prev) of `steps` periods of `controller` in the ideal plant (theta += u T) from `start`.
std::vector<LoopState> record_loop(control::Controller& controller, const task::TrackingProblem& problem,
                                   const Eigen::VectorXd& start, int steps);

}  // namespace holotrack::bench
