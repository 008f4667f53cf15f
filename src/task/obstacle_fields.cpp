// ObstacleSet's field table and its two-field rule (include/holotrack/task/obstacle_fields.hpp).
#include "holotrack/task/obstacle_fields.hpp"

#include "holotrack/task/problem_rules.hpp"

namespace holotrack::task {

const io::FieldTable<ObstacleSet>& obstacle_fields() {
  using S = ObstacleSet;
  static const io::FieldTable<S> table{
      io::number_field("min_distance", &S::min_distance_m, io::non_negative("a distance >= 0"), "m",
                       "d_s, the distance kept", io::length_units()),
      io::number_field("influence_distance", &S::influence_distance_m, io::any_finite("a finite distance"), "m",
                       "d_i, above d_s: the QP's velocity damper acts below it", io::length_units()),
      io::number_field("damper_speed_mps", &S::damper_speed_mps, io::positive("a speed > 0 m/s"), "m/s",
                       "xi of the velocity damper d' >= -xi (d - d_s) / (d_i - d_s)"),
      io::flag_field<S>("enforce", &S::enforce,
                        "`false`: distances are computed and logged only, and every method may run"),
      io::custom_field<S>("shapes", "sequence", "", "the obstacles, below"),
      io::custom_field<S>("bodies", "sequence", "", "the bodies of the arm, below"),
  };
  return table;
}

std::optional<std::string> influence_distance_problem(const ObstacleSet& set) {
  if (set.influence_distance_m > set.min_distance_m) return std::nullopt;
  return "expected influence_distance (" + format_rule_number(set.influence_distance_m) + " m) above min_distance (" +
         format_rule_number(set.min_distance_m) + " m)";
}

}  // namespace holotrack::task
