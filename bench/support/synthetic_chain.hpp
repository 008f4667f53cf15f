#pragma once
// Deterministic redundant chains for the scaling study (bench/scaling_bench.cpp): n revolute joints with
// axes alternating z, y (in the joint frame), links of 1/n m along x so the reach stays 1 m, limits
// +-2.5 rad, 2 rad/s. The start configuration curls the chain a quarter turn in the base xy-plane
// (pi/n on every z joint), with small alternating bends (+-0.1 rad) on the y joints, well away from
// singularities and joint limits.
#include <Eigen/Core>

#include "holotrack/control/controller.hpp"
#include "holotrack/model/robot.hpp"
#include "holotrack/task/problem.hpp"
#include "support/thesis_states.hpp"

namespace holotrack::bench {

model::Robot synthetic_chain(int n);
Eigen::VectorXd synthetic_start(int n);

// Where the constraints go.
enum class ConstraintLayout {
  SeparateLinks,  // m constraints of one displacement row each (z of F_c), at links n/3, n/2, 2n/3 (first m)
  OneLink,        // one constraint of m displacement rows (x, y, z of F_c, first m) at link n/2 (KC's case)
};

// The tip (0.5/n m beyond the last joint frame along x), m constraint rows (m = 0: none) on points 0.5/n m
// along x of their links, v_d = 0, and the eq 4.9 sinusoid (amplitudes 15, 45, 30 mm) about the start tip.
task::TrackingProblem synthetic_problem(int n, int m, ConstraintLayout layout, double period_s = 0.05);

}  // namespace holotrack::bench
