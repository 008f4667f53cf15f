#pragma once
// How many iterations an SQP with the exact Hessian of the Lagrangian takes on a step's program (control::
// HorizonProblem), to set beside the quasi-Newton SQP's (docs/performance.md, "The N = 10 step at 1e-8"). The Hessian
// is central differences of the Lagrangian's exact gradient (grad f - J' lambda with the multipliers of the last
// QP; programs with inequalities are refused; at a state's first iteration those of the state before, shifted by one
// stage), plus rho J'J (which leaves the QP's solution on its equalities unchanged, and convexifies along their
// normals), with its eigenvalues floored at 1e-6 of the largest (the objective maximises w: its curvature is negative).
// Each iteration is one QP with the own DenseQp and a full step; the stopping test is the SQP's (solvers/sqp.hpp, with
// its step_ratio and dual_ratio): a QP step |d|_inf <= step_ratio tolerance at a point meeting c to the tolerance, or a
// full step to such a point whose Lagrangian gradient (with the QP's multipliers) is below dual_ratio tolerance. Not
// timed (the differenced Hessian costs 2 n evaluations): the counters are newton_iterations (mean QPs per state),
// newton_converged_fraction (within 30 iterations) and, on the same states from the same warm starts' controller,
// quasi_newton_iterations.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <vector>

#include "holotrack/control/settings.hpp"
#include "holotrack/task/problem.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {

// One state per benchmark iteration (run it with Iterations(states.size()) to visit each once), from starts[k]
// (controller_warm_starts), rho the weight of J'J in the Hessian.
void count_newton_iterations(benchmark::State& state, const task::TrackingProblem& problem,
                             const control::SqpSettings& settings, const std::vector<LoopState>& states,
                             const std::vector<Eigen::VectorXd>& starts, double rho);

}  // namespace holotrack::bench
