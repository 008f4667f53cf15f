#pragma once
// What both nodes read at start: a scenario, one of its methods, and the problem that method runs
// (the method's own period T when it has one). Throws holotrack::Error naming the file, line and key.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "holotrack/control/method.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::ros_nodes {

struct ScenarioMethod {
  io::Scenario scenario;
  control::MethodSpec method;
  task::TrackingProblem problem;  // scenario.problem_for(method)
};

// method_name: a label or a type (kc, qp, sqp); empty takes the first method block. overrides as
// `holotrack run --set`, here one string "key=value;key=value" (the ~set parameter).
ScenarioMethod load_scenario_method(const std::string& path, const std::string& method_name,
                                    const std::string& overrides);

std::vector<std::pair<std::string, std::string>> parse_overrides(const std::string& text);

}  // namespace holotrack::ros_nodes
