#pragma once
// The rules of a tracking problem, one function each, and where a rule failed as data: the field path from the
// struct the rule is about down to the value. The scenario reader keeps the YAML node it read each path from and
// fails there (src/io/field_marks.hpp); TrackingProblem::validate spells the path as an Error key.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "holotrack/task/constraint.hpp"
#include "holotrack/task/remote_centre.hpp"
#include "holotrack/task/waypoint_trajectory.hpp"

namespace holotrack::task {

// One member, or one item of a list member: constraints[1].D[0] is {{"constraints", 1}, {"D", 0}}.
struct FieldStep {
  std::string member;
  int index = -1;  // 0-based item of a list member; -1: the member itself
  // Spelled out: the header is also built as C++17 (the ROS node).
  friend bool operator==(const FieldStep& a, const FieldStep& b) { return a.member == b.member && a.index == b.index; }
};
using FieldPath = std::vector<FieldStep>;

// A rule's failure: where (relative to the struct checked) and "expected ..., got ...".
struct RuleProblem {
  FieldPath path;
  std::string message;
};

// Waypoints: at least one, times increasing strictly. The first that fails (0-based row; nullopt: none given) and
// the message; `form` says what a waypoint is where it was written ("[t_s, x, y, z]", "after the header").
struct WaypointsProblem {
  std::optional<std::size_t> row;
  std::string message;
};
std::optional<WaypointsProblem> waypoints_problem(const std::vector<Waypoint>& waypoints, const std::string& form = {});

// Thesis 2.5 on one constraint (m < b, m < 6, unit independent rows, each a displacement or a rotation row; no
// rotation row when position_only) and v_d's size. Paths: D, D[r], vd, point (m >= b: where the point sits).
std::optional<RuleProblem> constraint_problem(const HolonomicConstraint& constraint, bool position_only);
// The tool shaft: both points on one link (path shaft_end), at least 1 mm long (shaft_end), on frame 3 or later
// (its 2 rows need m < b; path empty: the remote centre).
std::optional<RuleProblem> shaft_problem(const RemoteCentre& rcm);
// shaft_problem, finite points, and the shaft's frame on a chain of `dof` joints.
std::optional<RuleProblem> remote_centre_problem(const RemoteCentre& rcm, int dof);

// The path as an Error key: members joined by '.', an item by the name `name_of` gives it ("constraints.elbow")
// or else 1-based ("velocity_max[3]").
std::string path_key(const FieldPath& path, const std::function<std::optional<std::string>(const FieldStep&)>& name_of);

// The text of a number as a problem message writes it: 6 significant digits ("0.5", "1e-10").
std::string format_rule_number(double x);

}  // namespace holotrack::task
