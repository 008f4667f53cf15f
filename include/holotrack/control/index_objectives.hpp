#pragma once
// The manipulability-index terms of the SQP objective (SqpObjectiveWeights: min_semi_axis, inverse_condition,
// polytope_volume, extended_manipulability, null_space_manipulability, avoidance), each -weight * index at the
// end of the period, with its exact gradient in the angles (manipulability/index_gradients.hpp). The horizon
// program (horizon_problem.hpp) adds them to its other terms; docs/methods.md "SQP objectives".
#include <Eigen/Core>
#include <optional>

#include "holotrack/control/settings.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/index_gradients.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

class IndexObjectives {
 public:
  // Sizes every buffer; resolves the avoidance point on the robot and checks the failed joints (throws
  // holotrack::Error naming the key). problem must outlive this object.
  IndexObjectives(const task::TrackingProblem& problem, const SqpObjectiveWeights& weights);
  bool active() const { return weights_.has_index_terms(); }

  // sum of -weight * index at theta (kin holds compute_forward(theta), tip_J the tip's 6 x n Jacobian there);
  // adds the gradient to grad_theta. No allocation, no throw.
  double add_terms(const kinematics::Workspace& kin, const Eigen::Ref<const Eigen::VectorXd>& theta,
                   const kinematics::Matrix6X& tip_J, Eigen::Ref<Eigen::VectorXd> grad_theta);

 private:
  const task::TrackingProblem& problem_;
  SqpObjectiveWeights weights_;
  int n_;
  kinematics::Matrix6X tip_dJ_, link_J_, link_dJ_;
  manipulability::EllipsoidAxisGradient ellipsoid_;
  manipulability::ZonotopeVolumeGradient zonotope_;
  manipulability::ExtendedManipulabilityGradient extended_;
  std::optional<manipulability::NullSpaceManipulabilityGradient> null_space_;
  std::optional<model::PointOnLink> avoidance_point_;
  manipulability::AvoidanceGradient avoidance_;
  Eigen::VectorXd grad_;
};

}  // namespace holotrack::control
