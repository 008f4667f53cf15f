#pragma once
// A tracking problem: everything a controller is configured from (thesis chapter 3).
#include <memory>
#include <optional>
#include <vector>

#include "holotrack/model/robot.hpp"
#include "holotrack/task/constraint.hpp"
#include "holotrack/task/remote_centre.hpp"
#include "holotrack/task/obstacles.hpp"
#include "holotrack/task/problem_rules.hpp"
#include "holotrack/task/task_settings.hpp"
#include "holotrack/task/trajectory.hpp"

namespace holotrack::task {

struct TrackingProblem {
  std::shared_ptr<const model::Robot> robot;  // limits in robot->limits() are the ones enforced
  model::PointOnLink tip;                     // the end-effector point
  // period_s, position_only and constraint_feedback_per_s are TaskSettings' (task/task_settings.hpp), with its
  // defaults; settings() gives them back with its table's rules.
  bool position_only = TaskSettings{}.position_only;
  std::vector<HolonomicConstraint> constraints;
  std::shared_ptr<const Trajectory> trajectory;
  // Full pose only: the desired tip orientation as Z-Y-X RPY angles (rad) and their rates (rad/s), read through
  // the Trajectory interface (its three components are angles here). Null: hold the start orientation.
  std::shared_ptr<const Trajectory> orientation_rpy;
  double period_s = TaskSettings{}.period_s;  // T
  std::optional<RemoteCentre> remote_centre;  // a trocar the tool shaft must pass through (2 more constraint rows)
  std::optional<double> constraint_feedback_per_s;  // k_c (1/s); unset: default_feedback_fraction / T
  static constexpr double default_feedback_fraction = TaskSettings::default_feedback_fraction;

  double constraint_gain_per_s() const {
    return constraint_feedback_per_s.value_or(default_feedback_fraction / period_s);
  }
  ObstacleSet obstacles;  // distance constraints (QP, SQP); empty: none

  // The task scalars this problem holds, with `duration_s` (the run's, not the problem's) for the rest.
  TaskSettings settings(double duration_s = TaskSettings{}.duration_s) const {
    return {period_s, duration_s, position_only, constraint_feedback_per_s};
  }
  void apply(const TaskSettings& settings) {
    period_s = settings.period_s, position_only = settings.position_only;
    constraint_feedback_per_s = settings.constraint_feedback_per_s;
  }

  int dof() const { return robot->dof(); }
  int task_rows() const { return position_only ? 3 : 6; }
  int constraint_rows() const;  // sum of m over constraints (holonomic ones; the RCM's rows are not included)
  int remote_centre_rows() const { return remote_centre ? RemoteCentre::rows : 0; }
  // The first rule the problem breaks (T <= 0, a constraint infeasible by 2.5, m >= n, a bent shaft, a joint
  // without a finite velocity limit, ...), with the field path of the value: constraints[i]..., remote_centre...,
  // limits.velocity_max[i], orientation, and the key of a task_fields() field (period_s, constraint_feedback_per_s).
  // Obstacles are ObstacleSet's own.
  std::optional<RuleProblem> first_problem() const;
  // The path as an Error key: "constraints.<name>.D[2]", "limits.velocity_max[3]" (items 1-based).
  std::string key_of(const FieldPath& path) const;
  // Throws holotrack::Error (source, key_of(path), no line) for first_problem(), then the obstacles' own rules.
  void validate(const std::string& source) const;
};

}  // namespace holotrack::task
