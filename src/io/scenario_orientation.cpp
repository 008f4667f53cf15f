// The scenario's task.orientation: the desired tip orientation of a full-pose task, as Z-Y-X RPY angles (eq 2.8).
#include <cmath>
#include <numbers>

#include "holotrack/task/problem_rules.hpp"
#include "holotrack/task/waypoint_trajectory.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io::detail {
namespace {

enum class OrientationType { Hold, Constant, Sinusoids, Waypoints };

// The RPY error and the analytic Jacobian (eq 2.29) are singular at pitch = +-pi/2; a desired path must stay this
// far from it (0.1 rad: |E^-1| <= 1 / cos(pi/2 - 0.1) = 10).
constexpr double kPitchMargin_rad = 0.1;

std::shared_ptr<const task::Trajectory> read_rpy_sinusoids(const YamlNode& node, const Eigen::Vector3d& start_rpy) {
  node.check_keys({"type", "offset_rad", "offset_deg", "roll", "pitch", "yaw"});
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (const auto o = node.find_unit(angle_keys("offset"))) offset = o->node.as_vector(3, o->to_si);
  std::array<std::vector<task::SinusoidTerm>, 3> terms;
  const char* axes[3] = {"roll", "pitch", "yaw"};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const auto list = node.find(axes[axis]);
    if (!list) continue;
    for (const auto& item : list->items()) {
      item.check_keys({"amplitude_rad", "amplitude_deg", "omega_radps", "phase_rad", "phase_deg"});
      task::SinusoidTerm term;
      const auto amplitude = item.child_unit(angle_keys("amplitude"));
      term.amplitude_m = amplitude.node.as_number() * amplitude.to_si;  // rad: the Trajectory carries angles here
      term.omega_radps = item.child("omega_radps").as_number();
      if (const auto phase = item.find_unit(angle_keys("phase")))
        term.phase_rad = phase->node.as_number() * phase->to_si;
      terms[axis].push_back(term);
    }
  }
  return std::make_shared<task::SinusoidTrajectory>(start_rpy, offset, std::move(terms));
}

std::shared_ptr<const task::Trajectory> read_rpy_waypoints(const YamlNode& node, const Eigen::Vector3d& start_rpy) {
  node.check_keys({"type", "points_rad", "points_deg", "relative"});
  const auto points = node.child_unit(angle_keys("points"));
  const bool relative = node.find("relative") ? node.child("relative").as_bool() : true;
  std::vector<task::Waypoint> waypoints;
  const auto items = points.node.items();
  for (const auto& item : items) {
    const Eigen::VectorXd row = item.as_vector(4);  // [t_s, roll, pitch, yaw]
    waypoints.push_back({row[0], points.to_si * row.tail<3>()});
  }
  if (waypoints.empty()) points.node.fail("expected at least one waypoint [t_s, roll, pitch, yaw], got none");
  if (const auto bad = task::waypoint_times_problem(waypoints)) items[bad->first].fail(bad->second);
  std::shared_ptr<const task::Trajectory> out;
  at_node(points.node, [&] {
    out = std::make_shared<task::WaypointTrajectory>(waypoints, relative ? start_rpy : Eigen::Vector3d::Zero());
  });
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
