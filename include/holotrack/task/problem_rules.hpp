#pragma once
// Rules TrackingProblem::validate() applies to one value, for the scenario reader to apply at the value's node:
// nullopt when the value is acceptable, else "expected ..., got ..." (src/task/problem.cpp).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "holotrack/task/waypoint_trajectory.hpp"

namespace holotrack::task {

std::optional<std::string> period_problem(double period_s);           // every sampling period: T > 0 s
std::optional<std::string> feedback_gain_problem(double gain_per_s);  // the constraint feedback gain: k_c >= 0 1/s
// Waypoint times increase strictly: the 0-based index of the first that does not, and the message.
std::optional<std::pair<std::size_t, std::string>> waypoint_times_problem(const std::vector<Waypoint>& waypoints);

}  // namespace holotrack::task
