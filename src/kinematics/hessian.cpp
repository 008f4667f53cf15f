#include "holotrack/kinematics/hessian.hpp"

#include "holotrack/kinematics/forward.hpp"

namespace holotrack::kinematics {

void point_jacobian_derivatives(const model::Robot& robot, const Workspace& ws, const model::PointOnLink& point,
                                Eigen::Ref<Matrix6X> dJ) {
  const int n = robot.dof();
  const Eigen::Vector3d p = point_position_m(ws, point);
  dJ.setZero();
  for (int j = 0; j < point.frame; ++j) {
    const bool j_revolute = robot.joint(j).type == model::JointType::Revolute;
    const Eigen::Vector3d zj = ws.base_axis.col(j);
    const Eigen::Vector3d rj = p - ws.base_p_frame_m.col(j + 1);
    for (int i = 0; i < point.frame; ++i) {
      const bool i_revolute = robot.joint(i).type == model::JointType::Revolute;
      const Eigen::Vector3d zi = ws.base_axis.col(i);
      auto col = dJ.col(j * n + i);
      if (j_revolute) {
        if (j <= i) {  // joint j turns both z_i and p - o_i
          const Eigen::Vector3d dzi = zj.cross(zi);
          if (i_revolute) {
            const Eigen::Vector3d ri = p - ws.base_p_frame_m.col(i + 1);
            col.head<3>() = dzi.cross(ri) + zi.cross(zj.cross(ri));
            col.tail<3>() = dzi;
          } else {
            col.head<3>() = dzi;
          }
        } else if (i_revolute) {  // joint j after i moves only p
          col.head<3>() = zi.cross(zj.cross(rj));
        }
      } else if (j > i && i_revolute) {  // prismatic j after revolute i translates p
        col.head<3>() = zi.cross(zj);
      }
    }
  }
}

}  // namespace holotrack::kinematics
