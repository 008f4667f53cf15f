#include "holotrack/task/problem.hpp"

#include <cmath>

#include "holotrack/error.hpp"
#include "holotrack/io/field_table.hpp"
#include "holotrack/task/problem_rules.hpp"

namespace holotrack::task {

std::optional<std::string> period_problem(double period_s) {
  if (std::isfinite(period_s) && period_s > 0.0) return std::nullopt;
  return "expected a sampling period T > 0 s, got " + io::format_field_number(period_s);
}

std::optional<std::string> feedback_gain_problem(double gain_per_s) {
  if (std::isfinite(gain_per_s) && gain_per_s >= 0.0) return std::nullopt;
  return "expected a constraint feedback gain k_c >= 0 1/s (0: off), got " + io::format_field_number(gain_per_s);
}

std::optional<std::pair<std::size_t, std::string>> waypoint_times_problem(const std::vector<Waypoint>& waypoints) {
  for (std::size_t k = 1; k < waypoints.size(); ++k)
    if (!(waypoints[k].t_s > waypoints[k - 1].t_s))
      return std::pair{k,
                       "expected times that increase strictly, got t = " + io::format_field_number(waypoints[k].t_s) +
                           " s after " + io::format_field_number(waypoints[k - 1].t_s) + " s"};
  return std::nullopt;
}

int TrackingProblem::constraint_rows() const {
  int m = 0;
  for (const auto& c : constraints) m += c.rows();
  return m;
}

void TrackingProblem::validate(const std::string& source) const {
  if (!robot) throw Error({source, 0, "model"}, "no robot");
  if (!trajectory) throw Error({source, 0, "trajectory"}, "no trajectory");
  if (const auto problem = period_problem(period_s)) throw Error({source, 0, "period_s"}, *problem);
  if (orientation_rpy && position_only)
    throw Error({source, 0, "orientation"}, "a desired orientation needs the full-pose task (position_only: false)");
  for (const auto& c : constraints) task::validate(c, position_only, source);
  // Thesis 2.5's m < b over every constraint up to a link: the rows on frames 1..b all act on joints 1..b.
  for (const auto& c : constraints) {
    int rows_up_to = 0;
    for (const auto& other : constraints)
      if (other.frame() <= c.frame()) rows_up_to += other.rows();
    if (rows_up_to >= c.frame())
      throw Error({source, 0, "constraints." + c.name},
                  "expected fewer constraint rows on frames 1.." + std::to_string(c.frame()) +
                      " than b = " + std::to_string(c.frame()) +
                      " (thesis 2.5: m < b, all constraints up to this link), got " + std::to_string(rows_up_to));
  }
  if (remote_centre) {
    task::validate(*remote_centre, source);
    if (remote_centre->frame() > dof())
      throw Error({source, 0, "remote_centre"}, "the shaft's frame is not on the chain");
  }
  const int rows = constraint_rows() + remote_centre_rows();
  if (rows >= dof())
    throw Error({source, 0, "constraints"}, "expected fewer constraint rows than joints (thesis 2.5: m < n), got " +
                                                std::to_string(rows) + " for " + std::to_string(dof()) +
                                                (remote_centre ? " (the remote centre counts 2)" : ""));
  if (constraint_feedback_per_s)
    if (const auto problem = feedback_gain_problem(*constraint_feedback_per_s))
      throw Error({source, 0, "constraint_feedback_per_s"}, *problem);
  obstacles.validate(source);
  for (int i = 0; i < dof(); ++i)
    if (!std::isfinite(robot->limits().velocity_max[i]))
      throw Error({source, 0, "limits.velocity_max[" + std::to_string(i + 1) + "]"},
                  "expected a finite velocity limit for joint '" + robot->joint(i).name + "' (the URDF gives none)");
}

}  // namespace holotrack::task
