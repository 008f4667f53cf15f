#pragma once
// The kinematic Hessian: dJ/dq_j of a point's base-frame geometric Jacobian, for every joint j.
#include "holotrack/kinematics/workspace.hpp"

namespace holotrack::kinematics {

// dJ is 6 x (n*n): block j (columns j*n .. j*n+n-1) holds dJ/dq_j. O(n^2), no allocation.
void point_jacobian_derivatives(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                                Eigen::Ref<Matrix6X> dJ);

inline auto jacobian_derivative_block(Eigen::Ref<Matrix6X> dJ, int n, int j) { return dJ.middleCols(j * n, n); }

}  // namespace holotrack::kinematics
