#pragma once
// A scenario file, parsed and validated, in SI units (docs/scenario.md is the schema).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "holotrack/control/method.hpp"
#include "holotrack/io/field_table.hpp"
#include "holotrack/task/problem.hpp"
#include "holotrack/task/waypoint_trajectory.hpp"

namespace holotrack::io {

enum class PlantKind { Ideal, Kinematic, Mujoco };
const char* to_string(PlantKind kind);

// The simulated robot (thesis 2.3): an internal joint-velocity loop as a first-order lag (kinematic), or the arm's
// dynamics in MuJoCo with a velocity servo per joint (mujoco, sim::MujocoPlant).
struct PlantSpec {
  PlantKind kind = PlantKind::Ideal;
  double bandwidth_hz = 10.0;           // velocity loop, theta'' = 2 pi f (u - theta')
  int substeps = 10;                    // integration steps per control period
  double latency_s = 0.0;               // command delay (a multiple of T is exact)
  double encoder_resolution_rad = 0.0;  // quantisation of the measured angles (0 = none)
  double angle_noise_rad = 0.0;         // std of white noise on measured angles
  double position_disturbance_m = 0.0;  // amplitude of the tip accuracy disturbance (Baxter: 0.005)
  double link_error_m = 0.0;            // std of each component of each joint origin's error (sim/arm_errors.hpp)
  double joint_offset_rad = 0.0;        // std of each revolute joint's zero-offset error
  unsigned seed = 1;
  // mujoco only.
  std::string mjcf_path;                         // the MJCF, resolved; default: the scenario's URDF with extension .xml
  double timestep_s = 0.001;                     // largest MuJoCo step inside a period
  Eigen::VectorXd kv;                            // servo gains per joint (N m s/rad); empty: from bandwidth_hz
  bool gravity_compensation = true;              // the drive adds gravity (and Coriolis) torques
  static const FieldTable<PlantSpec>& fields();  // scenario_plant.cpp; `mjcf` is a Custom field (a path)
  // The table's rules (kv: none or one gain per joint); throws holotrack::Error naming "<key>.<field>".
  void validate(int dof, const std::string& source, const std::string& key = "plant") const;
};

struct Scenario {
  std::string source;  // the file it came from
  std::string name;
  std::string description;
  task::TrackingProblem problem;
  Eigen::VectorXd start_q;  // theta(0)
  double duration_s = 10.0;
  PlantSpec plant;
  std::vector<control::MethodSpec> methods;
  std::string urdf_path;              // the model file, resolved against the scenario's folder
  std::vector<std::string> warnings;  // soft issues, one line each ("key: message")

  // The problem as `method` runs it: problem with period_s replaced by the method's own, when it has one.
  task::TrackingProblem problem_for(const control::MethodSpec& method) const;
};

// Throws holotrack::Error naming the file, line and key. overrides are (dotted.key, value) pairs applied
// to the document before it is read (holotrack run --set), e.g. {"methods.0.alpha", "0.3"}.
Scenario load_scenario(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides = {});

// "dotted.key=value" -> {"dotted.key", "value"} (the text of one `--set`); throws holotrack::Error without '='.
std::pair<std::string, std::string> parse_override(const std::string& text);

// Waypoints from CSV: a header line naming the columns t_s,x_m,y_m,z_m (or x_mm,y_mm,z_mm), then one point per
// line; blank lines and lines starting with '#' are skipped. Converted to m. Throws holotrack::Error naming the
// file, line and column for unreadable files, wrong headers, wrong column counts, non-numbers, and times that do
// not increase strictly.
std::vector<task::Waypoint> read_waypoints_csv(const std::string& path);

}  // namespace holotrack::io
