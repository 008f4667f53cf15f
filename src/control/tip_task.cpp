#include "holotrack/control/tip_task.hpp"

#include <algorithm>
#include <cmath>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::control {
TipTask::TipTask(const task::TrackingProblem& problem)
    : trajectory_(problem.trajectory),
      tip_(problem.tip),
      rows_(problem.task_rows()),
      orientation_(problem),
      jacobian_(Eigen::MatrixXd::Zero(rows_, problem.dof())),
      error_(Eigen::VectorXd::Zero(rows_)),
      feedforward_(Eigen::VectorXd::Zero(rows_)),
      analytic_(kinematics::Matrix6X::Zero(6, problem.dof())) {}

void TipTask::evaluate(const kinematics::Workspace& kin, const kinematics::Matrix6X& tip_J, double t_s) {
  Eigen::Vector3d pd, pd_dot;
  trajectory_->evaluate(t_s, pd, pd_dot);
  const Eigen::Vector3d p = kinematics::point_position_m(kin, tip_);
  error_.head<3>() = pd - p;  // eq 2.32
  feedforward_.head<3>() = pd_dot;
  if (rows_ == 3) {
    jacobian_ = tip_J.topRows<3>();
    return;
  }
  rpy_rad_ = kinematics::rpy_from_rotation(kinematics::point_rotation(kin, tip_));
  orientation_.desired(t_s, rpy_rad_, desired_rpy_rad_, desired_rate_radps_);
  for (int i = 0; i < 3; ++i) error_[3 + i] = wrap_angle(desired_rpy_rad_[i] - rpy_rad_[i]);
  feedforward_.tail<3>() = desired_rate_radps_;
  rpy_rad_.y() = std::clamp(rpy_rad_.y(), -max_rpy_pitch_rad, max_rpy_pitch_rad);
  kinematics::analytic_jacobian(tip_J, rpy_rad_, analytic_);  // eq 2.29
  jacobian_ = analytic_;
}

void TipTask::analytic_to_geometric(const Eigen::Ref<const Eigen::VectorXd>& analytic,
                                    Eigen::Ref<Eigen::VectorXd> geometric) const {
  if (rows_ == 3) {
    geometric = analytic;
    return;
  }
  geometric.head<3>() = analytic.head<3>();
  geometric.tail<3>().noalias() = kinematics::rpy_rate_matrix(rpy_rad_) * analytic.tail<3>();  // omega = E(phi) phi'
}

}  // namespace holotrack::control
