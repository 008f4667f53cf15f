#pragma once
// The desired tip orientation of a full-pose task, as Z-Y-X roll-pitch-yaw angles (eq 2.8) and their rates.
// The orientation error is the wrapped RPY difference e_o = wrap(phi_d - phi) (eqs 2.31-2.32 with the
// analytic Jacobian of eq 2.29), the thesis' choice; docs/methods.md says why it is kept and where it fails
// (pitch = +-pi/2, where E(phi) of eq 2.28 is singular).
// Source: TrackingProblem::orientation_rpy when set; otherwise the orientation is held: phi_d is the tip's
// orientation at the first call after construction or reset(), with rates 0.
#include <Eigen/Core>
#include <memory>

#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

// E(phi) of eq 2.28 stays invertible while |pitch| <= pi/2 - 1e-6 (|E^-1| about 1e6 at worst).
inline constexpr double max_rpy_pitch_rad = 1.5707963267948966 - 1e-6;

double wrap_angle(double angle_rad);  // into (-pi, pi]
// The rotation angle (rad, in [0, pi]) between R(phi_a) and R(phi_b): the geodesic distance, free of the RPY
// singularity; what the metrics report as the angle error.
double rotation_angle_between(const Eigen::Vector3d& rpy_a_rad, const Eigen::Vector3d& rpy_b_rad);

// The three RPY tracking rows of the tip at kin (compute_forward has run): wrap(phi_d - RPY) (eqs 2.31-2.32). The
// second form also writes analytic_J = blkdiag(I, E^-1(phi)) base_J (eq 2.29, base_J the tip's 6 x n Jacobian at kin),
// so that d(error)/d(theta) = -analytic_J.bottomRows<3>(); pitch is kept off +-pi/2 there (max_rpy_pitch_rad).
// The one-step SQP and every stage of the receding-horizon SQP use them. No allocation.
Eigen::Vector3d orientation_error(const kinematics::Workspace& kin, const model::PointOnLink& tip,
                                  const Eigen::Vector3d& rpy_d_rad);
Eigen::Vector3d orientation_error(const kinematics::Workspace& kin, const model::PointOnLink& tip,
                                  const Eigen::Vector3d& rpy_d_rad,
                                  const Eigen::Ref<const kinematics::Matrix6X>& base_J,
                                  Eigen::Ref<kinematics::Matrix6X> analytic_J);

class OrientationReference {
 public:
  explicit OrientationReference(const task::TrackingProblem& problem);

  // phi_d(t) and phi_d'(t); current_rpy (the tip's RPY now) is latched when holding and not yet latched.
  // No allocation, no throw. A non-finite current_rpy is not latched (the next call tries again).
  void desired(double t_s, const Eigen::Vector3d& current_rpy_rad, Eigen::Ref<Eigen::Vector3d> rpy_rad,
               Eigen::Ref<Eigen::Vector3d> rate_radps);
  void reset() { latched_ = false; }
  bool holds() const { return trajectory_ == nullptr; }
  bool latched() const { return latched_; }

 private:
  std::shared_ptr<const task::Trajectory> trajectory_;
  bool latched_ = false;
  Eigen::Vector3d held_rpy_rad_ = Eigen::Vector3d::Zero();
};

}  // namespace holotrack::control
