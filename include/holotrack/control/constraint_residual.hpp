#pragma once
// The residual of the SQP program's constraint rows at the end of the first period (eq 3.84b and the remote centre),
// for HorizonProblem::first_stage_residuals.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "holotrack/control/remote_centre_rows.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/constrained.hpp"

namespace holotrack::control {

// max over the constraints of |A_i(theta_next) u_1..b - target_i|_inf (targets stacked in constraint order) and
// |e_rcm|_inf of the remote centre, with ws holding the kinematics at theta_next. work has at least the largest
// constraint's rows. No allocation.
double constraint_residual(const kinematics::Workspace& ws,
                           std::vector<manipulability::ConstrainedJacobian>& constrained,
                           std::optional<RemoteCentreRows>& rcm, const Eigen::Ref<const Eigen::VectorXd>& u,
                           const Eigen::Ref<const Eigen::VectorXd>& targets, Eigen::Ref<Eigen::VectorXd> work);

}  // namespace holotrack::control
