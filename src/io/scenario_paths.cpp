// The two path forms task.trajectory and task.orientation share: sinusoid terms per axis and waypoint rows.
#include "holotrack/task/path_fields.hpp"
#include "holotrack/task/problem_rules.hpp"
#include "scenario_fields.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io::detail {

task::SinusoidPath read_sinusoid_path(const YamlNode& node, task::PathQuantity quantity) {
  const auto& fields = task::sinusoid_path_fields(quantity);
  node.check_keys(keys_of(fields, {"type"}));
  const auto& term_fields = task::sinusoid_term_fields(quantity);

  task::SinusoidPath out;
  if (const auto o = find_field(node, fields.front())) out.offset = o->node.as_vector(3, o->to_si);
  const auto& axes = task::path_axes(quantity);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto list = node.find(axes[axis]);
    if (!list) continue;
    for (const auto& item : list->items()) {
      item.check_keys(keys_of(term_fields));
      task::SinusoidTerm term;  // amplitude in rad for an orientation's angles
      read_checked_fields(item, term_fields, FieldContext{}, term);
      out.terms[axis].push_back(term);
    }
  }
  return out;
}

std::vector<task::Waypoint> read_waypoint_rows(const YamlNode& points, double to_si, const std::string& form) {
  std::vector<task::Waypoint> out;
  const auto items = points.items();
  for (const auto& item : items) {
    const Eigen::VectorXd row = item.as_vector(4);  // [t_s, a, b, c], each finite
    out.push_back({row[0], to_si * row.tail<3>()});
  }
  if (const auto bad = task::waypoints_problem(out, form)) (bad->row ? items[*bad->row] : points).fail(bad->message);
  return out;
}

}  // namespace holotrack::io::detail
