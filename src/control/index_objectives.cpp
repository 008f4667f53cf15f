// The manipulability-index terms of the SQP objective (index_objectives.hpp).
#include "holotrack/control/index_objectives.hpp"

#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::control {

IndexObjectives::IndexObjectives(const task::TrackingProblem& problem, const SqpObjectiveWeights& weights)
    : problem_(problem),
      weights_(weights),
      n_(problem.dof()),
      tip_dJ_(kinematics::Matrix6X::Zero(6, weights.has_index_terms() ? n_ * n_ : 0)),
      link_J_(kinematics::Matrix6X::Zero(6, n_)),
      link_dJ_(kinematics::Matrix6X::Zero(6, weights.avoidance > 0.0 ? n_ * n_ : 0)),
      ellipsoid_(3, n_),
      zonotope_(3, n_),
      extended_(3, n_),
      avoidance_(3, 3, n_),
      grad_(Eigen::VectorXd::Zero(n_)) {
  if (weights.null_space_manipulability > 0.0) null_space_.emplace(3, n_, weights.failed_joints);
  if (weights.avoidance > 0.0)
    avoidance_point_ =
        problem.robot->point_on_link("avoidance_point", weights.avoidance_link, weights.avoidance_offset_m);
}

double IndexObjectives::add_terms(const kinematics::Workspace& kin, const Eigen::Ref<const Eigen::VectorXd>& theta,
                                  const kinematics::Matrix6X& tip_J, Eigen::Ref<Eigen::VectorXd> grad_theta) {
  const model::Robot& robot = *problem_.robot;
  const SqpObjectiveWeights& w = weights_;
  kinematics::point_jacobian_derivatives(robot, kin, problem_.tip, tip_dJ_);
  const auto J = tip_J.topRows<3>();     // S J_e (eq 4.1)
  const auto dJ = tip_dJ_.topRows<3>();  // S dJ_e/dq_j, block j
  double f = 0.0;
  const auto term = [&](double weight, double index) {  // -weight * index, gradient in grad_
    f -= weight * index;
    grad_theta.noalias() -= weight * grad_;
  };
  if (w.min_semi_axis > 0.0) term(w.min_semi_axis, ellipsoid_.min_semi_axis(J, dJ, grad_));
  if (w.inverse_condition > 0.0) term(w.inverse_condition, ellipsoid_.inverse_condition(J, dJ, grad_));
  if (w.polytope_volume > 0.0)  // eqs 2.52-2.54 with the symmetric velocity limits
    term(w.polytope_volume, zonotope_.compute(J, robot.limits().velocity_max, dJ, grad_));
  if (w.extended_manipulability > 0.0)  // eq 2.66
    term(w.extended_manipulability,
         extended_.compute(J, dJ, theta, robot.limits().position_lower, robot.limits().position_upper, grad_));
  if (null_space_) term(w.null_space_manipulability, null_space_->compute(J, dJ, grad_));  // eq 2.67
  if (avoidance_point_) {                                                                  // eq 2.60
    kinematics::point_jacobian(robot, kin, *avoidance_point_, link_J_);
    kinematics::point_jacobian_derivatives(robot, kin, *avoidance_point_, link_dJ_);
    term(w.avoidance, avoidance_.compute(link_J_.topRows<3>(), link_dJ_.topRows<3>(), J, dJ, grad_));
  }
  return f;
}

}  // namespace holotrack::control
