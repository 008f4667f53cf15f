// Manipulability of a point on the robot: kinematics + eq 2.49 with its gradient.
#include <limits>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::manipulability {

const char* to_string(JacobianRows rows) {
  switch (rows) {
    case JacobianRows::Position: return "position";
    case JacobianRows::Pose: return "pose";
  }
  return "unknown";
}

double point_manipulability(const model::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                            kinematics::Workspace& kin, const model::PointOnLink& point, JacobianRows rows,
                            Eigen::Ref<Eigen::VectorXd> grad, ManipulabilityWorkspace& ws) {
  const int n = robot.dof(), k = row_count(rows);
  if (q.size() != n || (grad.size() != 0 && grad.size() != n)) {  // programming error, no throw
    grad.setConstant(std::numeric_limits<double>::quiet_NaN());
    return std::numeric_limits<double>::quiet_NaN();
  }
  ws.resize(k, n);
  kinematics::compute_forward(robot, q, kin);
  kinematics::point_jacobian(robot, kin, point, ws.jacobian);
  const auto J = ws.jacobian.topRows(k);          // eq 4.1's selection S
  if (grad.size() == 0) return yoshikawa(J, ws);  // eq 2.49, no derivative term
  kinematics::point_jacobian_derivatives(robot, kin, point, ws.jacobian_derivatives);
  return yoshikawa_with_gradient(J, ws.jacobian_derivatives.topRows(k), grad, ws);
}

}  // namespace holotrack::manipulability
