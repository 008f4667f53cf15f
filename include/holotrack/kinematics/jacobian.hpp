#pragma once
// Geometric, body and analytic Jacobians of points on links (thesis 2.22-2.29, 2.40).
// Rows are [v; omega]; columns are the n joints (zero for joints after the point's frame).
#include <Eigen/Core>

#include "holotrack/kinematics/workspace.hpp"

namespace holotrack::kinematics {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Geometric Jacobian in the base frame: column i = [z_i x (p - o_i); z_i] (revolute), [z_i; 0] (prismatic). Eq 2.24.
void point_jacobian(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                    Eigen::Ref<Matrix6X> base_J);
// The same velocities expressed in the point's own frame: blkdiag(R^T, R^T) base_J.
void point_body_jacobian(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                         Eigen::Ref<Matrix6X> body_J);

// E(phi) with omega = E(phi) phi' for R = Rz Ry Rx (eq 2.8). The matrix printed as eq 2.28 belongs to
// the X-Y-Z convention; this one is consistent with eq 2.8 (see docs/kinematics.md).
Eigen::Matrix3d rpy_rate_matrix(const Eigen::Vector3d& rpy_rad);
// J_A = blkdiag(I, E^-1) J (eq 2.29), for the point's RPY angles. Undefined at pitch = +-pi/2.
void analytic_jacobian(const Eigen::Ref<const Matrix6X>& base_J, const Eigen::Vector3d& rpy_rad,
                       Eigen::Ref<Matrix6X> analytic_J);

// Phi mapping a twist expressed at F_i to F_j, given the pose of F_j in F_i (eq 2.40).
Matrix6 adjoint_to_child(const Eigen::Isometry3d& i_T_j);

Eigen::Matrix3d skew(const Eigen::Vector3d& v);

}  // namespace holotrack::kinematics
