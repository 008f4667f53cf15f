#include "holotrack/task/problem.hpp"

#include <cmath>
#include <sstream>

#include "holotrack/error.hpp"
#include "holotrack/io/field_table.hpp"
#include "holotrack/task/problem_rules.hpp"
#include "holotrack/task/task_fields.hpp"

namespace holotrack::task {

std::optional<WaypointsProblem> waypoints_problem(const std::vector<Waypoint>& waypoints, const std::string& form) {
  if (waypoints.empty())
    return WaypointsProblem{std::nullopt,
                            "expected at least one waypoint" + (form.empty() ? "" : " " + form) + ", got none"};
  for (std::size_t k = 1; k < waypoints.size(); ++k)
    if (!(waypoints[k].t_s > waypoints[k - 1].t_s))
      return WaypointsProblem{
          k, "expected times that increase strictly, got t = " + io::format_field_number(waypoints[k].t_s) +
                 " s after " + io::format_field_number(waypoints[k - 1].t_s) + " s"};
  return std::nullopt;
}

std::string format_rule_number(double x) {
  std::ostringstream text;
  text.precision(6);
  text << x;
  return text.str();
}

int TrackingProblem::constraint_rows() const {
  int m = 0;
  for (const auto& c : constraints) m += c.rows();
  return m;
}

std::optional<RuleProblem> TrackingProblem::first_problem() const {
  auto at = [](FieldPath path, std::string message) { return RuleProblem{std::move(path), std::move(message)}; };
  if (!robot) return at({{"model"}}, "no robot");
  if (!trajectory) return at({{"trajectory"}}, "no trajectory");
  if (const auto problem = io::first_problem(task_fields(), settings(), {task_rows(), dof()}))
    return at({{problem->first->si_key()}}, problem->second.message);
  if (orientation_rpy && position_only)
    return at({{"orientation"}}, "expected position_only: false for a desired orientation (full pose)");
  for (std::size_t i = 0; i < constraints.size(); ++i)
    if (auto problem = constraint_problem(constraints[i], position_only)) {
      problem->path.insert(problem->path.begin(), FieldStep{"constraints", static_cast<int>(i)});
      return problem;
    }
  // Thesis 2.5's m < b over every constraint up to a link: the rows on frames 1..b all act on joints 1..b.
  for (const auto& c : constraints) {
    int rows_up_to = 0;
    for (const auto& other : constraints)
      if (other.frame() <= c.frame()) rows_up_to += other.rows();
    if (rows_up_to >= c.frame())
      return at({{"constraints"}}, "expected fewer constraint rows on frames 1.." + std::to_string(c.frame()) +
                                       " than b = " + std::to_string(c.frame()) +
                                       " (thesis 2.5: m < b, all constraints up to this link), got " +
                                       std::to_string(rows_up_to));
  }
  if (remote_centre)
    if (auto problem = remote_centre_problem(*remote_centre, dof())) {
      problem->path.insert(problem->path.begin(), FieldStep{"remote_centre"});
      return problem;
    }
  const int rows = constraint_rows() + remote_centre_rows();
  if (rows >= dof())
    return at({{"constraints"}}, "expected fewer constraint rows than joints (thesis 2.5: m < n), got " +
                                     std::to_string(rows) + " for " + std::to_string(dof()) +
                                     (remote_centre ? " (the remote centre counts 2)" : ""));
  for (int i = 0; i < dof(); ++i)
    if (!std::isfinite(robot->limits().velocity_max[i]))
      return at({{"limits"}, {"velocity_max", i}},
                "expected a finite velocity limit for joint '" + robot->joint(i).name + "' (the URDF gives none)");
  return std::nullopt;
}

std::string path_key(const FieldPath& path,
                     const std::function<std::optional<std::string>(const FieldStep&)>& name_of) {
  std::string key;
  for (const auto& step : path) {
    if (!key.empty()) key += '.';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "." + std::string
    key += step.member;
    if (step.index < 0) continue;
    if (const auto name = name_of(step)) {
      key += '.';
      key += *name;  // named, as the scenario's keys are
    } else {
      key += '[';
      key += std::to_string(step.index + 1);
      key += ']';
    }
  }
  return key;
}

std::string TrackingProblem::key_of(const FieldPath& path) const {
  return path_key(path, [this](const FieldStep& step) -> std::optional<std::string> {
    const auto i = static_cast<std::size_t>(step.index);
    if (step.member == "constraints" && i < constraints.size()) return constraints[i].name;
    return std::nullopt;
  });
}

void TrackingProblem::validate(const std::string& source) const {
  if (const auto problem = first_problem()) throw Error({source, 0, key_of(problem->path)}, problem->message);
  obstacles.validate(source);
}

}  // namespace holotrack::task
