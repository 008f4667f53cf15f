#pragma once
// The floor of an SQP step (docs/performance.md, "The floor of a step"): the least work of any SQP with exact first
// derivatives on a step's program (control::HorizonProblem, any N) is to evaluate it at the warm start, solve one
// QP subproblem there, and evaluate it at the QP's point, which a solver must see before it may stop. Timed per
// state like the step benchmarks: median_us, p99_us, max_us (StepTimer) and the counters qp_mean_us (the QP's
// share), qp_active_mean (constraints active at its solution, the equalities among them), qp_changes_mean (its
// active-set changes from the warm start: constraints added after the equalities and the guesses, or dropped),
// start_feasible_fraction (warm starts that already meet the equalities to the tolerance),
// start_violation_median (|c|_inf there, m) and first_step_median / first_step_min (|d|_inf of the QP step, rad/s).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <vector>

#include "holotrack/control/settings.hpp"
#include "holotrack/task/problem.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {

// The warm start SqpController takes at each state when stepped through `states` in order: the plan it left at the
// state before, shifted by one stage (its last stage repeated); u_prev at every stage for the first.
std::vector<Eigen::VectorXd> controller_warm_starts(const task::TrackingProblem& problem,
                                                    const control::SqpSettings& settings,
                                                    const std::vector<LoopState>& states);

// The floor's work at states[k] from starts[k], cycling through the states. The QP is the own solver's (DenseQp
// through the inverse factor of B = mu I + the program's constant Hessian, the step's rows and bounds).
void time_step_floor(benchmark::State& state, const task::TrackingProblem& problem,
                     const control::SqpSettings& settings, const std::vector<LoopState>& states,
                     const std::vector<Eigen::VectorXd>& starts);

// The working set of the same first QP (the equalities, the rows and bounds the dense QP leaves active) solved over
// the stages by StageKkt (support/stage_kkt.hpp): median_us, p99_us, max_us of that solve alone, solved_fraction (it
// resolved the stages and its step is the dense QP's to 1e-8 relative) and max_difference. What a warm-started
// active-set QP over the stages pays per working set (docs/performance.md, "A stagewise QP at these sizes").
void time_stage_working_set(benchmark::State& state, const task::TrackingProblem& problem,
                            const control::SqpSettings& settings, const std::vector<LoopState>& states,
                            const std::vector<Eigen::VectorXd>& starts);

}  // namespace holotrack::bench
