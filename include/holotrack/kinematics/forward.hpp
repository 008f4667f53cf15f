#pragma once
// Forward kinematics of every joint frame and of points on links (thesis 2.10-2.17).
#include <Eigen/Geometry>

#include "holotrack/kinematics/workspace.hpp"

namespace holotrack::kinematics {

// Fills ws.base_R_frame, ws.base_p_frame_m and ws.base_axis for configuration q (eq 2.12). No allocation.
void compute_forward(const model::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws);

// Position and orientation of a point in the base frame; compute_forward must have run.
Eigen::Vector3d point_position_m(const Workspace& ws, const model::PointOnLink& point);
Eigen::Matrix3d point_rotation(const Workspace& ws, const model::PointOnLink& point);
Eigen::Isometry3d point_pose(const Workspace& ws, const model::PointOnLink& point);

// R(phi) = Rz(phi_z) Ry(phi_y) Rx(phi_x), phi = [roll, pitch, yaw] (eqs 2.8-2.9).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad);
// Inverse of the above (eqs 2.15-2.17); pitch in [-pi/2, pi/2].
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& rotation);

}  // namespace holotrack::kinematics
