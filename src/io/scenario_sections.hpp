#pragma once
// The scenario loader's sections, one file each (scenario_model.cpp, scenario_task.cpp, scenario_methods.cpp).
// Private to src/io: docs/scenario.md is the schema they implement.
#include <array>
#include <memory>
#include <string>

#include "holotrack/io/scenario.hpp"
#include "holotrack/io/yaml_reader.hpp"
#include "holotrack/number_text.hpp"
#include "holotrack/task/path_fields.hpp"
#include "holotrack/task/trajectory.hpp"

namespace holotrack::io::detail {

struct ModelSection {
  std::shared_ptr<const model::Robot> robot;
  model::PointOnLink tip;
  std::string urdf_path;
};

class FieldMarks;

// model: urdf, base_link, tip_link, tool_offset_m|mm, limits. `folder` resolves a relative urdf path. Marks
// limits.velocity_max at the limit's node, or at the urdf that gave it.
ModelSection read_model(const YamlNode& model, const std::string& folder, FieldMarks& marks);
// start: q_rad|q_deg, checked against the joint limits.
Eigen::VectorXd read_start(const YamlNode& start, const model::Robot& robot);
// task: period_s, duration_s, position_only, trajectory, constraints -> out.problem (robot and tip already set),
// out.duration_s, out.warnings; each value's node marked by its field path (period_s, constraints[i].D[r], ...).
void read_task(const YamlNode& task, const std::string& folder, Scenario& out, FieldMarks& marks);
// plant: `folder` resolves a relative mjcf path; without one, a mujoco plant uses urdf_path with extension .xml.
// kv has one gain or `dof`.
PlantSpec read_plant(const YamlNode& plant, const std::string& folder, const std::string& urdf_path, int dof);
// task.orientation (full pose): hold | constant | sinusoids | waypoints, placed relative to start_rpy (the tip's
// RPY at theta(0)) where relative; checked to keep the desired pitch off +-pi/2 over the run. Null for hold.
std::shared_ptr<const task::Trajectory> read_orientation(const YamlNode& orientation, const Eigen::Vector3d& start_rpy,
                                                         double duration_s, double period_s);
// obstacles: min_distance, influence_distance, damper_speed_mps, shapes (sphere | capsule | plane), bodies.
task::ObstacleSet read_obstacles(const YamlNode& obstacles, const model::Robot& robot);
std::vector<control::MethodSpec> read_methods(const YamlNode& methods, int task_rows, const model::Robot& robot);

// A sinusoid path's offset and terms per axis (task::sinusoid_path_fields, sinusoid_term_fields), in SI units.
task::SinusoidPath read_sinusoid_path(const YamlNode& node, task::PathQuantity quantity);
// A list of waypoint rows [[t_s, a, b, c], ...], a, b, c scaled by to_si: at least one (else the error writes a
// row as `form`, "[t_s, x, y, z]"), times increasing strictly (task::waypoints_problem), errors at the row.
// What it returns meets task::WaypointTrajectory's rules.
std::vector<task::Waypoint> read_waypoint_rows(const YamlNode& points, double to_si, const std::string& form);

// Radians and degrees are refused for prismatic joints (their values are metres); key names the offender.
void require_revolute(const YamlNode& node, const model::Robot& robot, const std::string& what);

std::string joint_label(const model::Robot& robot, int i);  // "joint 3 'right_e0'"

}  // namespace holotrack::io::detail
