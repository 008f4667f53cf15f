#include "holotrack/kinematics/jacobian.hpp"

#include <cmath>

#include "holotrack/kinematics/forward.hpp"

namespace holotrack::kinematics {

void point_jacobian(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                    Eigen::Ref<Matrix6X> base_J) {
  const Eigen::Vector3d p = point_position_m(ws, point);
  const Eigen::Index n = base_J.cols(), stride = base_J.outerStride();
  double* out = base_J.data();
  const double* z_all = ws.base_axis.data();
  const double* o_all = ws.base_p_frame_m.data();
  for (Eigen::Index i = 0; i < n; ++i, out += stride) {
    if (i >= point.frame) {  // joints after the point's frame do not move it
      for (int r = 0; r < 6; ++r) out[r] = 0.0;
      continue;
    }
    const double* z = z_all + 3 * i;
    if (robot.joint(static_cast<int>(i)).type == model::JointType::Revolute) {
      const double* o = o_all + 3 * (i + 1);  // a revolute axis passes through the origin of F_{i+1}
      const double r0 = p.x() - o[0], r1 = p.y() - o[1], r2 = p.z() - o[2];
      out[0] = z[1] * r2 - z[2] * r1;  // z_i x (p - o_i), eq 2.24
      out[1] = z[2] * r0 - z[0] * r2;
      out[2] = z[0] * r1 - z[1] * r0;
      out[3] = z[0], out[4] = z[1], out[5] = z[2];
    } else {
      out[0] = z[0], out[1] = z[1], out[2] = z[2];
      out[3] = out[4] = out[5] = 0.0;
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
  e << cy * cz, -sz, 0.0, cy * sz, cz, 0.0, -sy, 0.0, 1.0;
  return e;
}

void analytic_jacobian(const Eigen::Ref<const Matrix6X>& base_J, const Eigen::Vector3d& rpy_rad,
                       Eigen::Ref<Matrix6X> analytic_J) {
  // E^-1 in closed form (det E = cos(pitch)).
  const double cy = std::cos(rpy_rad.y()), sy = std::sin(rpy_rad.y());
  const double cz = std::cos(rpy_rad.z()), sz = std::sin(rpy_rad.z());
  Eigen::Matrix3d e_inv;
  e_inv << cz / cy, sz / cy, 0.0, -sz, cz, 0.0, cz * sy / cy, sz * sy / cy, 1.0;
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
