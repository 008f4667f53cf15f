#pragma once
// The joint-limit potential of Table 3.4 (KC row "Manipulator joint angle limits"):
//   beta(theta) = -1/(2n) sum_i ((theta_i - (theta+_i + theta-_i)/2) / (theta+_i - theta-_i))^2,
// largest (0) at the middle of every range; phi = K_0 (dbeta/dtheta)^T pushes joints towards the middle.
#include <Eigen/Core>

#include "holotrack/model/robot.hpp"

namespace holotrack::control {

// beta(theta); a joint with an unbounded or empty range contributes 0. No allocation.
double joint_limit_potential(const model::JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& theta);
// (dbeta/dtheta)^T into gradient (size n): -(theta_i - mid_i) / (n (theta+_i - theta-_i)^2). No allocation.
void joint_limit_potential_gradient(const model::JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& theta,
                                    Eigen::Ref<Eigen::VectorXd> gradient);

}  // namespace holotrack::control
