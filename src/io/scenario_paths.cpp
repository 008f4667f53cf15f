// The two path forms task.trajectory and task.orientation share: sinusoid terms per axis and waypoint rows.
#include "holotrack/task/problem_rules.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io::detail {

SinusoidSpec read_sinusoid_spec(const YamlNode& node, const std::string& unit_base,
                                const std::array<std::string, 3>& axes) {
  const bool angles = unit_base == "rad";
  const UnitKeys offset_keys = angles ? angle_keys("offset") : length_keys("offset");
  const UnitKeys amplitude_keys = angles ? angle_keys("amplitude") : length_keys("amplitude");
  std::vector<std::string> keys{"type"};
  for (const auto& name : names_of(offset_keys)) keys.push_back(name);
  keys.insert(keys.end(), axes.begin(), axes.end());
  node.check_keys(keys);
  std::vector<std::string> term_keys = names_of(amplitude_keys);
  term_keys.insert(term_keys.end(), {"omega_radps", "phase_rad", "phase_deg"});

  SinusoidSpec out;
  if (const auto o = node.find_unit(offset_keys)) out.offset = o->node.as_vector(3, o->to_si);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto list = node.find(axes[axis]);
    if (!list) continue;
    for (const auto& item : list->items()) {
      item.check_keys(term_keys);
      task::SinusoidTerm term;
      const auto amplitude = item.child_unit(amplitude_keys);
      term.amplitude_m = amplitude.node.as_number() * amplitude.to_si;  // rad for an orientation's angles
      term.omega_radps = item.child("omega_radps").as_number();
      if (const auto phase = item.find_unit(angle_keys("phase")))
        term.phase_rad = phase->node.as_number() * phase->to_si;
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
