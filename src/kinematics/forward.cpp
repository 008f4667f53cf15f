#include "holotrack/kinematics/forward.hpp"

#include <cmath>

namespace holotrack::kinematics {
namespace {

// Rotation about a unit axis by angle (Rodrigues).
Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), v = 1.0 - c;
  Eigen::Matrix3d r;
  r << c + a.x() * a.x() * v, a.x() * a.y() * v - a.z() * s, a.x() * a.z() * v + a.y() * s,
      a.y() * a.x() * v + a.z() * s, c + a.y() * a.y() * v, a.y() * a.z() * v - a.x() * s,
      a.z() * a.x() * v - a.y() * s, a.z() * a.y() * v + a.x() * s, c + a.z() * a.z() * v;
  return r;
}

}  // namespace

void compute_forward(const model::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) {
  ws.q = q;
  ws.base_R_frame[0].setIdentity();
  ws.base_p_frame_m.col(0).setZero();
  const int n = robot.dof();
  for (int i = 0; i < n; ++i) {
    const model::Joint& joint = robot.joint(i);
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Matrix3d& parent_R = ws.base_R_frame[k];
    // T_{0,i} = T_{0,i-1} * parent_T_joint * motion(q_i)   (eq 2.12)
    const Eigen::Matrix3d joint_R = parent_R * joint.parent_T_joint.linear();
    Eigen::Vector3d origin = ws.base_p_frame_m.col(i) + parent_R * joint.parent_T_joint.translation();
    const Eigen::Vector3d axis = joint_R * joint.axis_in_joint;
    if (joint.type == model::JointType::Revolute) {
      ws.base_R_frame[k + 1].noalias() = joint_R * axis_rotation(joint.axis_in_joint, q[i]);
    } else {
      ws.base_R_frame[k + 1] = joint_R;
      origin += axis * q[i];
    }
    ws.base_p_frame_m.col(i + 1) = origin;
    ws.base_axis.col(i) = axis;
  }
  ws.forward_valid = true;
}

Eigen::Vector3d point_position_m(const Workspace& ws, const model::PointOnLink& point) {
  const auto f = static_cast<std::size_t>(point.frame);
  return ws.base_p_frame_m.col(point.frame) + ws.base_R_frame[f] * point.offset_in_frame_m;
}

Eigen::Matrix3d point_rotation(const Workspace& ws, const model::PointOnLink& point) {
  return ws.base_R_frame[static_cast<std::size_t>(point.frame)] * point.frame_R_point;
}

Eigen::Isometry3d point_pose(const Workspace& ws, const model::PointOnLink& point) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = point_rotation(ws, point);
  t.translation() = point_position_m(ws, point);
  return t;
}

Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& r) {
  return {std::atan2(r(2, 1), r(2, 2)),                                     // eq 2.15
          std::atan2(-r(2, 0), std::sqrt(r(2, 1) * r(2, 1) + r(2, 2) * r(2, 2))),  // eq 2.16
          std::atan2(r(1, 0), r(0, 0))};                                    // eq 2.17
}

}  // namespace holotrack::kinematics
