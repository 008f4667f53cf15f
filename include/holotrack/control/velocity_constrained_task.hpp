#pragma once
// KC with a velocity constraint over all n joints, A u = v (the remote centre: A = J_rcm, 2 x n, b = n in the
// constrained-Jacobian theory of docs/constrained.md, where J_r = J_e Z and there are no joints after b):
//   u = A^+ v + M^+ (u_p - J A^+ v) + P (I - M^+ M) phi,   P = I - A^+ A,  M = J P
// which is eqs 3.6 and 3.12 with Z Z' = P: A u = v exactly, J u = u_p when M has full row rank, and phi (the
// joint-limit gradient) moves in the null space of both.
#include <Eigen/Core>

#include "holotrack/control/pseudoinverse.hpp"

namespace holotrack::control {

class VelocityConstrainedTask {
 public:
  VelocityConstrainedTask(int task_rows, int constraint_rows, int dof, PseudoinverseSettings settings);  // allocates

  // J (k x n), u_p (k), A (c x n), v (c), phi (n, or empty for none) -> u (n). No allocation.
  void solve(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& u_p,
             const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& v,
             const Eigen::VectorXd* phi, Eigen::Ref<Eigen::VectorXd> u);
  const Pseudoinverse& task_pseudoinverse() const { return pinv_m_; }

 private:
  int k_, n_;
  Pseudoinverse pinv_a_, pinv_m_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd x0_, r_, y_, w_;
};

}  // namespace holotrack::control
