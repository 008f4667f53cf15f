#pragma once
// The kinematic Hessian: dJ/dq_j of a point's base-frame geometric Jacobian, for every joint j.
#include "holotrack/kinematics/workspace.hpp"

namespace holotrack::kinematics {

// dJ is 6 x (n*n): block j (columns j*n .. j*n+n-1) holds dJ/dq_j. O(n^2), no allocation.
void point_jacobian_derivatives(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                                Eigen::Ref<Matrix6X> dJ);

// Block j of dJ (= dJ/dq_j, 6 x n), as a Map holding the data pointer and stride by value: it stays valid when
// the argument was a temporary Eigen::Ref (a Block of a by-value Ref would dangle once the Ref is destroyed).
using DerivativeBlock = Eigen::Map<Matrix6X, 0, Eigen::OuterStride<>>;
using ConstDerivativeBlock = Eigen::Map<const Matrix6X, 0, Eigen::OuterStride<>>;
inline DerivativeBlock jacobian_derivative_block(Eigen::Ref<Matrix6X> dJ, int n, int j) {
  return {dJ.data() + dJ.outerStride() * j * n, 6, n, Eigen::OuterStride<>(dJ.outerStride())};
}
inline DerivativeBlock jacobian_derivative_block(Matrix6X& dJ, int n, int j) {
  return {dJ.data() + dJ.outerStride() * j * n, 6, n, Eigen::OuterStride<>(dJ.outerStride())};
}
inline ConstDerivativeBlock jacobian_derivative_block(const Matrix6X& dJ, int n, int j) {
  return {dJ.data() + dJ.outerStride() * j * n, 6, n, Eigen::OuterStride<>(dJ.outerStride())};
}

}  // namespace holotrack::kinematics
