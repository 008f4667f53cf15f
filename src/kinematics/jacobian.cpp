#include "holotrack/kinematics/jacobian.hpp"

#include <cmath>

#include "holotrack/kinematics/forward.hpp"

namespace holotrack::kinematics {

void point_jacobian(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                    Eigen::Ref<Matrix6X> base_J) {
  const Eigen::Vector3d p = point_position_m(ws, point);
  base_J.setZero();
  for (int i = 0; i < point.frame; ++i) {
    const auto z = ws.base_axis.col(i);
    if (robot.joint(i).type == model::JointType::Revolute) {
      base_J.col(i).head<3>() = z.cross(p - ws.base_p_frame_m.col(i + 1));  // eq 2.24
      base_J.col(i).tail<3>() = z;
    } else {
      base_J.col(i).head<3>() = z;
    }
  }
}

void point_body_jacobian(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                         Eigen::Ref<Matrix6X> body_J) {
  point_jacobian(robot, ws, point, body_J);
  const Eigen::Matrix3d Rt = point_rotation(ws, point).transpose();
  for (Eigen::Index c = 0; c < body_J.cols(); ++c) {
    body_J.col(c).head<3>() = Rt * body_J.col(c).head<3>().eval();
    body_J.col(c).tail<3>() = Rt * body_J.col(c).tail<3>().eval();
  }
}

Eigen::Matrix3d rpy_rate_matrix(const Eigen::Vector3d& rpy) {
  // omega = phi_z' e_z + phi_y' Rz e_y + phi_x' Rz Ry e_x
  const double cy = std::cos(rpy.y()), sy = std::sin(rpy.y()), cz = std::cos(rpy.z()), sz = std::sin(rpy.z());
  Eigen::Matrix3d e;
  e << cy * cz, -sz, 0.0,
       cy * sz, cz, 0.0,
       -sy, 0.0, 1.0;
  return e;
}

void analytic_jacobian(const Eigen::Ref<const Matrix6X>& base_J, const Eigen::Vector3d& rpy_rad,
                       Eigen::Ref<Matrix6X> analytic_J) {
  // E^-1 in closed form (det E = cos(pitch)).
  const double cy = std::cos(rpy_rad.y()), sy = std::sin(rpy_rad.y());
  const double cz = std::cos(rpy_rad.z()), sz = std::sin(rpy_rad.z());
  Eigen::Matrix3d e_inv;
  e_inv << cz / cy, sz / cy, 0.0,
           -sz, cz, 0.0,
           cz * sy / cy, sz * sy / cy, 1.0;
  analytic_J.topRows<3>() = base_J.topRows<3>();
  analytic_J.bottomRows<3>().noalias() = e_inv * base_J.bottomRows<3>();  // eq 2.29
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

Matrix6 adjoint_to_child(const Eigen::Isometry3d& i_T_j) {
  const Eigen::Matrix3d Rt = i_T_j.linear().transpose();
  Matrix6 phi = Matrix6::Zero();
  phi.topLeftCorner<3, 3>() = Rt;
  phi.topRightCorner<3, 3>() = -Rt * skew(i_T_j.translation());  // eq 2.40
  phi.bottomRightCorner<3, 3>() = Rt;
  return phi;
}

}  // namespace holotrack::kinematics
