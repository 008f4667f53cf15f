#pragma once
// The thesis 4.5 problem on Baxter (b = 4, constraint point 0.05 m from F_4, D = [1 0 0 0 0 0]),
// shared by the controller tests. As in the thesis, without the constraint feedback (k_c = 0): tests of the
// feedback set constraint_feedback_per_s themselves.
#include <memory>
#include <numbers>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/task/problem.hpp"
#include "support/models.hpp"

namespace holotrack::test {

inline Eigen::VectorXd table_4_2_start() {
  using std::numbers::pi;
  Eigen::VectorXd q(7);
  q << pi / 6, -pi / 6, pi / 3, pi / 4, -pi / 3, pi / 4, 0.0;
  return q;
}

inline task::TrackingProblem thesis_4_5_problem(double period_s = 0.05, bool with_constraint = true) {
  task::TrackingProblem p;
  p.robot = std::make_shared<const model::Robot>(baxter_thesis());
  p.tip = tip_point(*p.robot);
  p.position_only = true;
  p.period_s = period_s;
  p.constraint_feedback_per_s = 0.0;
  if (with_constraint) {
    task::HolonomicConstraint c;
    c.name = "plane";
    c.point = p.robot->point_on_frame("c", 4, Eigen::Vector3d(0.05, 0.0, 0.0));
    c.D = Eigen::MatrixXd::Zero(1, 6);
    c.D(0, 0) = 1.0;
    c.vd = task::ConstraintVelocity::zero(1);
    p.constraints.push_back(c);
  }
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, table_4_2_start(), ws);
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(
      task::SinusoidTrajectory::thesis_4_9(kinematics::point_position_m(ws, p.tip)));
  return p;
}

// The 4.5 problem with distance constraints: a ball above the tip's position at `start` and a table below it, d_s = 10
// mm, influence 60 mm, a tool sphere and a forearm capsule (4 pairs).
inline task::TrackingProblem thesis_4_5_obstacle_problem(const Eigen::VectorXd& start = table_4_2_start()) {
  auto problem = thesis_4_5_problem(0.05, true);
  kinematics::Workspace ws(*problem.robot);
  kinematics::compute_forward(*problem.robot, start, ws);
  const Eigen::Vector3d tip = kinematics::point_position_m(ws, problem.tip);
  auto& set = problem.obstacles;
  set.min_distance_m = 0.01;
  set.influence_distance_m = 0.06;
  set.obstacles.push_back({"ball", geometry::Sphere{tip + Eigen::Vector3d(0.0, 0.03, 0.06), 0.03}});
  set.obstacles.push_back({"table", geometry::Plane{Eigen::Vector3d::UnitZ(), tip.z() - 0.04}});
  set.bodies.push_back({"tool", problem.tip, problem.tip, 0.02});
  set.bodies.push_back({"forearm", problem.robot->point_on_frame("f5", 5, Eigen::Vector3d::Zero()), problem.tip, 0.02});
  return problem;
}

}  // namespace holotrack::test
