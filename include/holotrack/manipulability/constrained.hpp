#pragma once
// The constrained Jacobian and the constrained manipulability indexes w_b (eq 2.68) and w_r (eq 2.69),
// with exact gradients, in the consistent reading of thesis 2.5 that holotrack defines (docs/constrained.md):
//   A   = D Phi_cb J_b                      (m x b: joint velocities 1..b -> constrained velocity, eq 2.43)
//   Z   = orthonormal basis of null(A)      (b x (b-m)), so theta'_1..b = Z u_f + A^+ v_d
//   J_r = [ S J_e1 Z , S J_e2 ]             (k x (n-m), k = 3 position-only or 6)
//   w_b = vol(S J_b), J_b the Jacobian of F_b's origin over joints 1..b;  w_r = vol(J_r)
// vol() is sqrt(det(J J^T)) for wide J (sqrt(det(J^T J)) for tall J; see gram_volume.hpp).
#include <Eigen/Core>
#include <Eigen/QR>

#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/gram_volume.hpp"
#include "holotrack/task/constraint.hpp"

namespace holotrack::manipulability {

class ConstrainedJacobian {
 public:
  // How much compute() produces; each level includes the ones above it.
  enum class Level {
    ConstraintRows,  // J_c and A only (for equality residuals and constraint_rows_derivative_times)
    Indexes,         // + J_e, Z, J_r, w_b, w_r (and the QR behind apply_pseudoinverse)
    Gradients,       // + dw_b/dq, dw_r/dq: contractions of the kinematic Hessians, which are never formed
    Everything,      // + dA/dq_j for every j (constraint_rows_derivative)
  };

  // Allocates every buffer; the constraint must be valid (task::constraint_problem).
  ConstrainedJacobian(const model::Robot& robot, const model::PointOnLink& tip,
                      const task::HolonomicConstraint& constraint, bool position_only);

  // Everything at the configuration of `kin` (compute_forward must have run). With gradients,
  // also dw_b/dq and dw_r/dq over all n joints (Level::Gradients). No allocation, no throw.
  void compute(const kinematics::Workspace& kin, bool with_gradients) {
    compute(kin, with_gradients ? Level::Gradients : Level::Indexes);
  }
  void compute(const kinematics::Workspace& kin, Level level);
  // After compute() at a configuration with the same joints 1..b (J_c, A, Z, J_b, w_b and its gradient, A^+ are
  // functions of those joints only), recomputes what depends on the joints after b: J_e, J_r, w_r and, at
  // Level::Gradients, dw_r/dq. The results are those of compute(kin, level) bit for bit, at less cost (finite
  // differences of outboard joints, control::ManipulabilityModel). level is Indexes or Gradients, and at most the
  // level of that compute(). No allocation, no throw.
  void compute_outboard(const kinematics::Workspace& kin, Level level);

  int dof() const { return n_; }
  int b() const { return b_; }
  int m() const { return m_; }
  int task_rows() const { return k_; }

  const kinematics::Matrix6X& tip_jacobian() const { return Je_; }     // 6 x n, base frame
  const Eigen::MatrixXd& constraint_rows() const { return A_; }        // A, m x b
  const Eigen::MatrixXd& null_basis() const { return Z_; }             // Z, b x (b-m)
  const Eigen::MatrixXd& constrained_jacobian() const { return Jr_; }  // J_r, k x (n-m)
  double w_b() const { return w_b_; }
  double w_r() const { return w_r_; }
  const Eigen::VectorXd& grad_w_b() const { return grad_w_b_; }
  const Eigen::VectorXd& grad_w_r() const { return grad_w_r_; }
  // dA/dq_j (m x b), for j = 0..n-1; valid after Level::Everything (zero for j >= b).
  Eigen::Ref<const Eigen::MatrixXd> constraint_rows_derivative(int j) const { return dA_.middleCols(j * b_, b_); }
  // Column j of out (m x n) is (dA/dq_j) v for the joint velocities v (size b) of joints 1..b: what the
  // Jacobian of A(q) v needs, in O(n m) instead of O(n b m). Valid after any level, with kin unchanged.
  void constraint_rows_derivative_times(const kinematics::Workspace& kin, const Eigen::Ref<const Eigen::VectorXd>& v,
                                        Eigen::Ref<Eigen::MatrixXd> out) const;
  // Smallest over largest |R_ii| of the QR of A^T: near 0 when the constraint rows are degenerate.
  double constraint_conditioning() const { return conditioning_; }

  // x = A^+ y (minimum-norm joint velocities 1..b giving constrained velocity y). No allocation.
  void apply_pseudoinverse(const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::VectorXd> x) const;

 private:
  void compute_gradients(const kinematics::Workspace& kin);
  void compute_gradient_w_r(const kinematics::Workspace& kin);  // needs A^+ (pinv_) from compute_gradients

  const model::Robot* robot_;
  int n_, b_, m_, k_;
  model::PointOnLink tip_, constraint_point_, frame_b_origin_;
  Eigen::MatrixXd D_;
  kinematics::Matrix6X Je_, Jc_, Jb_;
  mutable kinematics::Matrix6X twist_derivatives_;  // (dJ_c/dq_j) v, 6 x n
  Eigen::MatrixXd W_, A_, dA_, Z_, Jr_, M_, pinv_, JeP_, Xe_, Xc_, dAv_;
  Eigen::VectorXd unit_m_, unit_b_, contraction_;
  Eigen::MatrixXd qr_;  // Householder QR of A^T (b x m): R above the diagonal, the reflectors below
  Eigen::VectorXd tau_;
  mutable Eigen::VectorXd y_work_;
  GramVolume vol_b_, vol_r_;
  double w_b_ = 0.0, w_r_ = 0.0, conditioning_ = 0.0;
  Eigen::VectorXd grad_w_b_, grad_w_r_;
};

}  // namespace holotrack::manipulability
