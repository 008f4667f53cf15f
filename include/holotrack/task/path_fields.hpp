#pragma once
// The keys of the two path forms task.trajectory and task.orientation share, as field tables
// (holotrack/io/field_table.hpp): a sinusoid path (an offset and terms per axis) and a waypoint path. The
// scenario's path reader checks keys and reads each term through them, and docs/scenario.md's tables of those
// keys are generated from them (holotrack schema). A path carries the tip position (m / mm) or the tip's
// roll-pitch-yaw angles (rad / deg); phases are angles in either.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "holotrack/io/field_table.hpp"
#include "holotrack/task/trajectory.hpp"

namespace holotrack::task {

enum class PathQuantity { Position, Angles };

// The axis keys of a path: x, y, z (Position) or roll, pitch, yaw (Angles).
const std::array<std::string, 3>& path_axes(PathQuantity quantity);

// type: sinusoids. Offset and amplitudes in m for a position, rad for angles.
struct SinusoidPath {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::array<std::vector<SinusoidTerm>, 3> terms;
};
// offset and one Custom field per axis (a list of terms); read by the path reader.
const io::FieldTable<SinusoidPath>& sinusoid_path_fields(PathQuantity quantity);
// One term of an axis: amplitude (required), omega_radps (required), phase (default 0).
const io::FieldTable<SinusoidTerm>& sinusoid_term_fields(PathQuantity quantity);

// type: waypoints. The points (or, for a position, a CSV file) are Custom fields read by the path reader.
struct WaypointPath {
  bool relative = true;  // the points are displacements from the start's value
};
const io::FieldTable<WaypointPath>& waypoint_path_fields(PathQuantity quantity);

}  // namespace holotrack::task
