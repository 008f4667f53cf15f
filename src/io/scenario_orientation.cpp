// The scenario's task.orientation: the desired tip orientation of a full-pose task, as Z-Y-X RPY angles (eq 2.8).
#include <cmath>
#include <numbers>

#include "holotrack/task/problem_rules.hpp"
#include "holotrack/task/waypoint_trajectory.hpp"
#include "scenario_fields.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io::detail {
namespace {

enum class OrientationType { Hold, Constant, Sinusoids, Waypoints };

// The RPY error and the analytic Jacobian (eq 2.29) are singular at pitch = +-pi/2; a desired path must stay this
// far from it (0.1 rad: |E^-1| <= 1 / cos(pi/2 - 0.1) = 10).
constexpr double kPitchMargin_rad = 0.1;

std::shared_ptr<const task::Trajectory> read_rpy_sinusoids(const YamlNode& node, const Eigen::Vector3d& start_rpy) {
  task::SinusoidPath path = read_sinusoid_path(node, task::PathQuantity::Angles);  // the Trajectory carries angles
  return std::make_shared<task::SinusoidTrajectory>(start_rpy, path.offset, std::move(path.terms));
}

std::shared_ptr<const task::Trajectory> read_rpy_waypoints(const YamlNode& node, const Eigen::Vector3d& start_rpy) {
  const auto& fields = task::waypoint_path_fields(task::PathQuantity::Angles);
  node.check_keys(keys_of(fields, {"type"}));
  const auto points = node.child_unit(fields[0].spellings());
  task::WaypointPath path;
  read_fields(node, fields, FieldContext{}, path);
  const std::vector<task::Waypoint> waypoints =
      read_waypoint_rows(points.node, points.to_si, "[t_s, roll, pitch, yaw]");
  const auto out =
      std::make_shared<task::WaypointTrajectory>(waypoints, path.relative ? start_rpy : Eigen::Vector3d::Zero());
  return out;
}

}  // namespace

std::shared_ptr<const task::Trajectory> read_orientation(const YamlNode& node, const Eigen::Vector3d& start_rpy,
                                                         double duration_s, double period_s) {
  node.expect_map();
  const auto type = node.child("type").as_enum<OrientationType>({{"hold", OrientationType::Hold},
                                                                 {"constant", OrientationType::Constant},
                                                                 {"sinusoids", OrientationType::Sinusoids},
                                                                 {"waypoints", OrientationType::Waypoints}});
  std::shared_ptr<const task::Trajectory> out;
  switch (type) {
    case OrientationType::Hold: node.check_keys({"type"}); return nullptr;
    case OrientationType::Constant: {
      node.check_keys({"type", "rpy_rad", "rpy_deg"});
      const auto rpy = node.child_unit(angle_keys("rpy"));
      out = std::make_shared<task::SinusoidTrajectory>(rpy.node.as_vector(3, rpy.to_si), Eigen::Vector3d::Zero(),
                                                       std::array<std::vector<task::SinusoidTerm>, 3>{});
      break;
    }
    case OrientationType::Sinusoids: out = read_rpy_sinusoids(node, start_rpy); break;
    case OrientationType::Waypoints: out = read_rpy_waypoints(node, start_rpy); break;
  }
  // The desired pitch must stay off the RPY singularity over the run (sampled at every control instant).
  const int samples = static_cast<int>(std::floor(duration_s / period_s + 1e-9)) + 1;
  Eigen::Vector3d rpy, rate;
  for (int k = 0; k < samples; ++k) {
    const double t = k * period_s;
    out->evaluate(t, rpy, rate);
    if (!(std::abs(rpy.y()) <= std::numbers::pi / 2 - kPitchMargin_rad))
      node.fail("expected a desired pitch within +-(pi/2 - " + format_number(kPitchMargin_rad) +
                ") rad (the RPY error is singular at +-pi/2), got " + format_number(rpy.y()) +
                " rad at t = " + format_number(t) + " s");
  }
  return out;
}

}  // namespace holotrack::io::detail
