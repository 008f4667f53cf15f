#include "holotrack/control/remote_centre_rows.hpp"

#include <algorithm>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::control {

RemoteCentreRows::RemoteCentreRows(const model::Robot& robot, const task::RemoteCentre& rcm)
    : robot_(&robot),
      rcm_(rcm),
      axis_link_(rcm.axis_in_frame()),
      normal_link_{rcm.normal_in_frame(0), rcm.normal_in_frame(1)},
      length_m_((rcm.shaft_end.offset_in_frame_m - rcm.shaft_start.offset_in_frame_m).norm()),
      point_J_(kinematics::Matrix6X::Zero(6, robot.dof())),
      J_(Eigen::MatrixXd::Zero(2, robot.dof())) {}

void RemoteCentreRows::compute(const kinematics::Workspace& kin, bool with_jacobian) {
  const int f = rcm_.frame();
  const Eigen::Matrix3d& R = kin.base_R_frame[static_cast<std::size_t>(f)];
  const Eigen::Vector3d p1 = kinematics::point_position_m(kin, rcm_.shaft_start);
  const Eigen::Vector3d r = rcm_.trocar_m - p1;
  const Eigen::Vector3d s = R * axis_link_;
  Eigen::Vector3d n[2];
  for (int i = 0; i < 2; ++i) {
    n[i] = R * normal_link_[i];
    error_[i] = n[i].dot(r);
  }
  insertion_m_ = s.dot(r);
  const double along = std::clamp(insertion_m_, 0.0, length_m_);
  segment_distance_m_ = (r - along * s).norm();
  if (!with_jacobian) return;
  kinematics::point_jacobian(*robot_, kin, rcm_.shaft_start, point_J_);
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d lever = n[i].cross(r);
    J_.row(i).noalias() = lever.transpose() * point_J_.bottomRows<3>();
    J_.row(i).noalias() -= n[i].transpose() * point_J_.topRows<3>();
  }
}

}  // namespace holotrack::control
