#pragma once
// The tip task shared by KC (eqs 2.31-2.33, 3.2) and QP (eq 3.28a): the error e_p = p_d(t) - p_e,
// the feedforward p_d'(t) and the analytic task Jacobian J_Ae of eq 2.29.
// Position-only: 3 rows (x, y, z of the tip in the base frame). Otherwise 6 rows [position; RPY (eq 2.8)].
// The desired orientation comes from control::OrientationReference: problem.orientation_rpy, or held at the
// tip's orientation at the first evaluation after construction or reset(), with desired RPY rates 0.
#include <Eigen/Core>
#include <memory>

#include "holotrack/control/orientation_reference.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

class TipTask {
 public:
  explicit TipTask(const task::TrackingProblem& problem);

  // At the configuration of kin (compute_forward has run), with tip_J the tip's base-frame geometric
  // Jacobian (6 x n), at time t. No allocation, no throw.
  void evaluate(const kinematics::Workspace& kin, const kinematics::Matrix6X& tip_J, double t_s);

  int rows() const { return rows_; }
  const Eigen::MatrixXd& jacobian() const { return jacobian_; }        // J_Ae, rows x n
  const Eigen::VectorXd& error() const { return error_; }              // e_p: m, and rad (RPY differences in (-pi, pi])
  const Eigen::VectorXd& feedforward() const { return feedforward_; }  // p_d'(t): m/s, and phi_d'(t): rad/s
  // Analytic rates [p'; phi'] -> geometric rows [v; omega] = [p'; E(phi) phi'] (a copy when position-only).
  void analytic_to_geometric(const Eigen::Ref<const Eigen::VectorXd>& analytic,
                             Eigen::Ref<Eigen::VectorXd> geometric) const;

  void reset() { orientation_.reset(); }
  const Eigen::Vector3d& desired_rpy() const { return desired_rpy_rad_; }  // phi_d(t) of the last evaluation

 private:
  std::shared_ptr<const task::Trajectory> trajectory_;
  model::PointOnLink tip_;
  int rows_;
  OrientationReference orientation_;
  Eigen::Vector3d desired_rpy_rad_ = Eigen::Vector3d::Zero(), desired_rate_radps_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rad_ = Eigen::Vector3d::Zero();  // at the last evaluation (pitch kept off +-pi/2)
  Eigen::MatrixXd jacobian_;
  Eigen::VectorXd error_, feedforward_;
  kinematics::Matrix6X analytic_;
};

}  // namespace holotrack::control
