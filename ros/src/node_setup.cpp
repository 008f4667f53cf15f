#include "holotrack_ros/node_setup.hpp"

#include "holotrack/error.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::ros_nodes {

std::vector<std::pair<std::string, std::string>> parse_overrides(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(';', begin), text.size());
    std::string item = text.substr(begin, end - begin);
    const std::size_t first = item.find_first_not_of(" \t");
    if (first != std::string::npos) {
      item = item.substr(first, item.find_last_not_of(" \t") - first + 1);
      out.push_back(io::parse_override(item));
    }
    begin = end + 1;
  }
  return out;
}

ScenarioMethod load_scenario_method(const std::string& path, const std::string& method_name,
                                    const std::string& overrides) {
  if (path.empty()) throw Error({"", 0, "~scenario"}, "expected the path of a scenario file");
  io::Scenario scenario = io::load_scenario(path, parse_overrides(overrides));
  if (scenario.methods.empty()) throw Error({path, 0, "methods"}, "expected at least one method block");
  std::vector<std::string> names;
  if (!method_name.empty()) names.push_back(method_name);
  const std::size_t index = sim::select_methods(scenario, names, "~method").front();
  control::MethodSpec method = scenario.methods[index];
  task::TrackingProblem problem = scenario.problem_for(method);
  return {std::move(scenario), std::move(method), std::move(problem)};
}

}  // namespace holotrack::ros_nodes
