#include "holotrack/control/orientation_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::control {

double wrap_angle(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

double rotation_angle_between(const Eigen::Vector3d& rpy_a_rad, const Eigen::Vector3d& rpy_b_rad) {
  const Eigen::Matrix3d relative =
      kinematics::rotation_from_rpy(rpy_a_rad).transpose() * kinematics::rotation_from_rpy(rpy_b_rad);
  // atan2 of |sin| and cos from the skew and symmetric parts: accurate near 0 and near pi, unlike acos of the trace.
  const Eigen::Vector3d axis(relative(2, 1) - relative(1, 2), relative(0, 2) - relative(2, 0),
                             relative(1, 0) - relative(0, 1));
  return std::atan2(0.5 * axis.norm(), 0.5 * (relative.trace() - 1.0));
}

Eigen::Vector3d orientation_error(const kinematics::Workspace& kin, const model::PointOnLink& tip,
                                  const Eigen::Vector3d& rpy_d_rad) {
  const Eigen::Vector3d rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(kin, tip));
  Eigen::Vector3d error;
  for (int i = 0; i < 3; ++i) error[i] = wrap_angle(rpy_d_rad[i] - rpy[i]);
  return error;
}

Eigen::Vector3d orientation_error(const kinematics::Workspace& kin, const model::PointOnLink& tip,
                                  const Eigen::Vector3d& rpy_d_rad,
                                  const Eigen::Ref<const kinematics::Matrix6X>& base_J,
                                  Eigen::Ref<kinematics::Matrix6X> analytic_J) {
  Eigen::Vector3d rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(kin, tip));
  Eigen::Vector3d error;
  for (int i = 0; i < 3; ++i) error[i] = wrap_angle(rpy_d_rad[i] - rpy[i]);
  rpy.y() = std::clamp(rpy.y(), -max_rpy_pitch_rad, max_rpy_pitch_rad);
  kinematics::analytic_jacobian(base_J, rpy, analytic_J);
  return error;
}

OrientationReference::OrientationReference(const task::TrackingProblem& problem)
    : trajectory_(problem.orientation_rpy) {}

void OrientationReference::desired(double t_s, const Eigen::Vector3d& current_rpy_rad,
                                   Eigen::Ref<Eigen::Vector3d> rpy_rad, Eigen::Ref<Eigen::Vector3d> rate_radps) {
  if (trajectory_) {
    trajectory_->evaluate(t_s, rpy_rad, rate_radps);
    return;
  }
  if (!latched_ && current_rpy_rad.allFinite()) {
    held_rpy_rad_ = current_rpy_rad;
    latched_ = true;
  }
  rpy_rad = held_rpy_rad_;
  rate_radps.setZero();
}

}  // namespace holotrack::control
