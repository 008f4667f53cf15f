// The keys of a sinusoid path and a waypoint path (include/holotrack/task/path_fields.hpp).
#include "holotrack/task/path_fields.hpp"

namespace holotrack::task {
namespace {

bool angles(PathQuantity quantity) { return quantity == PathQuantity::Angles; }

std::vector<io::UnitSpelling> value_units(PathQuantity quantity) {
  return angles(quantity) ? io::angle_units() : io::length_units();
}

// The start the path is placed from: p(0) = FK(theta(0)) or phi(0) = RPY(theta(0)).
std::string start_name(PathQuantity quantity) { return angles(quantity) ? "phi(0)" : "p(0)"; }

// "m / mm" or "rad / deg", then what follows.
std::string unit_words(PathQuantity quantity, const std::string& rest) {
  return (angles(quantity) ? "rad / deg" : "m / mm") + rest;
}

io::FieldTable<SinusoidPath> make_sinusoid_path_fields(PathQuantity quantity) {
  using S = SinusoidPath;
  io::FieldTable<S> table{io::spelled(io::custom_field<S>("offset", unit_words(quantity, ", 3 values"), "`[0, 0, 0]`",
                                                          "constant offset from " + start_name(quantity)),
                                      value_units(quantity))};
  for (const auto& axis : path_axes(quantity))
    table.push_back(io::custom_field<S>(axis, "sequence of terms", "none", "the terms of " + axis));
  return table;
}

io::FieldTable<SinusoidTerm> make_sinusoid_term_fields(PathQuantity quantity) {
  using S = SinusoidTerm;
  return {
      io::required(io::number_field("amplitude", &S::amplitude_m, io::any_finite("a finite amplitude"),
                                    angles(quantity) ? "rad" : "m", "a_k", value_units(quantity))),
      io::required(io::number_field("omega_radps", &S::omega_radps, io::any_finite("a finite angular frequency"),
                                    "rad/s", "omega_k")),
      io::number_field("phase", &S::phase_rad, io::any_finite("a finite phase"), "rad", "phase_k", io::angle_units()),
  };
}

io::FieldTable<WaypointPath> make_waypoint_path_fields(PathQuantity quantity) {
  using S = WaypointPath;
  const auto& axes = path_axes(quantity);
  const std::string row = "`[[t_s, " + axes[0] + ", " + axes[1] + ", " + axes[2] + "], ...]`";
  io::FieldTable<S> table{
      io::spelled(io::custom_field<S>("points", angles(quantity) ? "s and rad / s and deg" : "s and m / s and mm", "",
                                      row + ", times strictly increasing"),
                  value_units(quantity))};
  if (!angles(quantity))
    table.push_back(
        io::custom_field<S>("file", "path", "",
                            "a CSV file: a header line `t_s,x_m,y_m,z_m` (or `t_s,x_mm,y_mm,z_mm`), "
                            "then one point per line; blank lines and lines starting with `#` are skipped"));
  table.push_back(io::flag_field<S>(
      "relative", &S::relative,
      "`true`: the points are displacements from " + start_name(quantity) + "; `false`: values in the base frame"));
  return table;
}

}  // namespace

const std::array<std::string, 3>& path_axes(PathQuantity quantity) {
  static const std::array<std::string, 3> position{"x", "y", "z"}, rpy{"roll", "pitch", "yaw"};
  return angles(quantity) ? rpy : position;
}

const io::FieldTable<SinusoidPath>& sinusoid_path_fields(PathQuantity quantity) {
  static const io::FieldTable<SinusoidPath> position = make_sinusoid_path_fields(PathQuantity::Position),
                                            rpy = make_sinusoid_path_fields(PathQuantity::Angles);
  return angles(quantity) ? rpy : position;
}

const io::FieldTable<SinusoidTerm>& sinusoid_term_fields(PathQuantity quantity) {
  static const io::FieldTable<SinusoidTerm> position = make_sinusoid_term_fields(PathQuantity::Position),
                                            rpy = make_sinusoid_term_fields(PathQuantity::Angles);
  return angles(quantity) ? rpy : position;
}

const io::FieldTable<WaypointPath>& waypoint_path_fields(PathQuantity quantity) {
  static const io::FieldTable<WaypointPath> position = make_waypoint_path_fields(PathQuantity::Position),
                                            rpy = make_waypoint_path_fields(PathQuantity::Angles);
  return angles(quantity) ? rpy : position;
}

}  // namespace holotrack::task
