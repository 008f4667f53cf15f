#include "support/synthetic_chain.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "holotrack/kinematics/forward.hpp"

namespace holotrack::bench {

model::Robot synthetic_chain(int n) {
  const double link_m = 1.0 / n;
  std::vector<model::Joint> joints;
  std::vector<model::LinkPlacement> links{{"link0", 0, Eigen::Isometry3d::Identity()}};
  model::JointLimits limits{Eigen::VectorXd::Constant(n, -2.5), Eigen::VectorXd::Constant(n, 2.5),
                            Eigen::VectorXd::Constant(n, 2.0)};
  for (int i = 0; i < n; ++i) {
    model::Joint j;
    j.name = "j" + std::to_string(i + 1);
    j.type = model::JointType::Revolute;
    j.parent_T_joint = Eigen::Isometry3d::Identity();
    if (i > 0) j.parent_T_joint.translation() = Eigen::Vector3d(link_m, 0.0, 0.0);
    j.axis_in_joint = i % 2 == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    joints.push_back(j);
    links.push_back({"link" + std::to_string(i + 1), i + 1, Eigen::Isometry3d::Identity()});
  }
  links.push_back({"tool", n, Eigen::Isometry3d(Eigen::Translation3d(link_m, 0.0, 0.0))});
  return model::Robot("synthetic" + std::to_string(n), joints, links, limits, "bench synthetic chain");
}

Eigen::VectorXd synthetic_start(int n) {
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = i % 2 == 0 ? std::numbers::pi / n : (i % 4 == 1 ? 0.1 : -0.1);
  return q;
}

task::TrackingProblem synthetic_problem(int n, int m, ConstraintLayout layout, double period_s) {
  task::TrackingProblem p;
  p.robot = std::make_shared<const model::Robot>(synthetic_chain(n));
  p.tip = p.robot->point_on_link("tip", "tool", Eigen::Vector3d::Zero());
  p.position_only = true;
  p.period_s = period_s;
  const Eigen::Vector3d offset(0.5 / n, 0.0, 0.0);
  if (layout == ConstraintLayout::SeparateLinks) {
    const int frames[3] = {n / 3, n / 2, (2 * n) / 3};
    for (int k = 0; k < m; ++k) {
      task::HolonomicConstraint c;
      c.name = "plane" + std::to_string(k + 1);
      c.point = p.robot->point_on_frame("c" + std::to_string(k + 1), frames[k], offset);
      c.D = Eigen::MatrixXd::Zero(1, 6);
      c.D(0, 2) = 1.0;
      c.vd = task::ConstraintVelocity::zero(1);
      p.constraints.push_back(c);
    }
  } else if (m > 0) {
    task::HolonomicConstraint c;
    c.name = "point";
    c.point = p.robot->point_on_frame("c", (n + 1) / 2, offset);
    c.D = Eigen::MatrixXd::Zero(m, 6);
    for (int r = 0; r < m; ++r) c.D(r, r) = 1.0;
    c.vd = task::ConstraintVelocity::zero(m);
    p.constraints.push_back(c);
  }
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, synthetic_start(n), ws);
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(
      task::SinusoidTrajectory::thesis_4_9(kinematics::point_position_m(ws, p.tip)));
  p.validate("bench synthetic problem");
  return p;
}

}  // namespace holotrack::bench
