#pragma once
// Shared test fixtures: the project's model files and random chains.
#include <random>
#include <string>

#include "holotrack/model/robot.hpp"

namespace holotrack::test {

std::string model_path(const std::string& relative);  // relative to the source tree's models/
model::Robot baxter_thesis();                         // base -> thesis_end_effector, Table 4.1 limits
model::Robot baxter_official();                       // base -> right_hand, official limits
// Tip point of a chain: the origin of its last link (the tip link of the selection).
model::PointOnLink tip_point(const model::Robot& robot);

// A random serial chain of n joints: random origins (up to 0.3 m), axes mixed (canonical and
// arbitrary), prismatic joints with probability prismatic_probability.
model::Robot random_chain(std::mt19937& rng, int n, double prismatic_probability = 0.2);
Eigen::VectorXd random_configuration(std::mt19937& rng, const model::Robot& robot);

// How many random cases a test runs: base * HOLOTRACK_TEST_SCALE (env, default 1).
int scaled_count(int base);

}  // namespace holotrack::test
