#include "holotrack/kinematics/workspace.hpp"

namespace holotrack::kinematics {

Workspace::Workspace(const model::Robot& robot)
    : q(Eigen::VectorXd::Zero(robot.dof())),
      base_R_frame(static_cast<std::size_t>(robot.dof() + 1), Eigen::Matrix3d::Identity()),
      base_p_frame_m(Eigen::Matrix3Xd::Zero(3, robot.dof() + 1)),
      base_axis(Eigen::Matrix3Xd::Zero(3, robot.dof())) {}

}  // namespace holotrack::kinematics
