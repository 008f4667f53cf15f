#pragma once
// The kinematic Hessian: dJ/dq_j of a point's base-frame geometric Jacobian, for every joint j.
#include "holotrack/kinematics/workspace.hpp"

namespace holotrack::kinematics {

// dJ is 6 x (n*n): block j (columns j*n .. j*n+n-1) holds dJ/dq_j. O(n^2), no allocation.
void point_jacobian_derivatives(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                                Eigen::Ref<Matrix6X> dJ);

// The kinematic Hessian of a point is a function of its Jacobian alone (see hessian.cpp), so the products below
// take the point's base-frame Jacobian base_J (6 x n, point_jacobian) and never form dJ.
//
// The Hessian contracted with a fixed matrix: g_j = sum_i <X.col(i), (dJ/dq_j).col(i)>, j = 0..n-1, over the first
// X.cols() <= n columns and the first X.rows() rows (3: the linear part only; 6: [v; omega]). Every gradient of the
// form dw/dq_j = w <X, dJ/dq_j> (gram_volume.hpp) is one such contraction. O(n) by a prefix and a suffix sum, no
// allocation.
void contract_jacobian_derivatives(const model::Robot& robot, const Eigen::Ref<const Matrix6X>& base_J,
                                   const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::VectorXd> g);

// Column j of out (6 x n) is (dJ/dq_j) v, v acting on the first v.size() <= n columns: the derivatives of the
// twist J v along every joint. O(n), no allocation.
void jacobian_derivatives_times(const model::Robot& robot, const Eigen::Ref<const Matrix6X>& base_J,
                                const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Matrix6X> out);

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
