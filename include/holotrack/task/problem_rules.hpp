#pragma once
// Rules TrackingProblem::validate() applies to one value, for the scenario reader to apply at the value's node:
// nullopt when the value is acceptable, else "expected ..., got ..." (src/task/problem.cpp).
#include <optional>
#include <string>

namespace holotrack::task {

std::optional<std::string> period_problem(double period_s);         // every sampling period: T > 0 s
std::optional<std::string> feedback_gain_problem(double gain_per_s);  // the constraint feedback gain: k_c >= 0 1/s

}  // namespace holotrack::task
