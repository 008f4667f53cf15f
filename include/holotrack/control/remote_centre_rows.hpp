#pragma once
// The two rows of a remote centre of motion (task/remote_centre.hpp, derivation in docs/constrained.md):
//   e_i(theta) = n_i' (c - p_1),  i = 1, 2          n_i = R_link n_i^link, p_1 the shaft start, c the trocar
//   de_i/dtheta = (n_i x (c - p_1))' J_omega - n_i' J_v(p_1)      (2 x n, exact)
// since dn_i/dtheta_j = omega_j x n_i and (omega_j x n_i)'(c - p_1) = omega_j'(n_i x (c - p_1)).
// KC and QP impose J_rcm u = -k_c e (the linearisation with the constraint feedback gain), SQP e(theta + uT) = 0.
#include <Eigen/Core>

#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/task/remote_centre.hpp"

namespace holotrack::control {

class RemoteCentreRows {
 public:
  RemoteCentreRows(const model::Robot& robot, const task::RemoteCentre& rcm);  // allocates

  // At the configuration of kin (compute_forward has run); with_jacobian also fills jacobian(). No allocation.
  void compute(const kinematics::Workspace& kin, bool with_jacobian);

  const Eigen::Vector2d& error() const { return error_; }   // e (m)
  const Eigen::MatrixXd& jacobian() const { return J_; }    // de/dtheta, 2 x n (m/rad)
  double line_distance_m() const { return error_.norm(); }  // distance from c to the shaft's line
  // Distance from c to the shaft segment [p_1, p_2] (= line_distance_m() while c lies between the two points),
  // and how far along the shaft from p_1 the trocar's projection lies (m).
  double segment_distance_m() const { return segment_distance_m_; }
  double insertion_m() const { return insertion_m_; }

 private:
  const model::Robot* robot_;
  task::RemoteCentre rcm_;
  Eigen::Vector3d axis_link_, normal_link_[2];
  double length_m_;
  kinematics::Matrix6X point_J_;
  Eigen::Vector2d error_ = Eigen::Vector2d::Zero();
  Eigen::MatrixXd J_;
  double segment_distance_m_ = 0.0, insertion_m_ = 0.0;
};

}  // namespace holotrack::control
