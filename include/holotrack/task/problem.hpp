#pragma once
// A tracking problem: everything a controller is configured from (thesis chapter 3).
#include <memory>
#include <vector>

#include "holotrack/model/robot.hpp"
#include "holotrack/task/constraint.hpp"
#include "holotrack/task/obstacles.hpp"
#include "holotrack/task/trajectory.hpp"

namespace holotrack::task {

struct TrackingProblem {
  std::shared_ptr<const model::Robot> robot;  // limits in robot->limits() are the ones enforced
  model::PointOnLink tip;                     // the end-effector point
  bool position_only = true;                  // S of eq 4.1 on the tip task and the indexes
  std::vector<HolonomicConstraint> constraints;
  std::shared_ptr<const Trajectory> trajectory;
  // Full pose only: the desired tip orientation as Z-Y-X RPY angles (rad) and their rates (rad/s), read through
  // the Trajectory interface (its three components are angles here). Null: hold the start orientation.
  std::shared_ptr<const Trajectory> orientation_rpy;
  double period_s = 0.05;  // T
  ObstacleSet obstacles;   // distance constraints (QP, SQP); empty: none

  int dof() const { return robot->dof(); }
  int task_rows() const { return position_only ? 3 : 6; }
  int constraint_rows() const;  // sum of m over constraints
  // Throws holotrack::Error (file, key) when T <= 0, a constraint is infeasible (2.5), etc.
  void validate(const std::string& source) const;
};

}  // namespace holotrack::task
