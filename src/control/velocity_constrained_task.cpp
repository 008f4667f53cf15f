#include "holotrack/control/velocity_constrained_task.hpp"

namespace holotrack::control {

VelocityConstrainedTask::VelocityConstrainedTask(int task_rows, int constraint_rows, int dof,
                                                 PseudoinverseSettings settings)
    : k_(task_rows),
      n_(dof),
      pinv_a_(constraint_rows, dof, settings),
      pinv_m_(task_rows, dof, settings),
      M_(Eigen::MatrixXd::Zero(task_rows, dof)),
      x0_(Eigen::VectorXd::Zero(dof)),
      r_(Eigen::VectorXd::Zero(task_rows)),
      y_(Eigen::VectorXd::Zero(dof)),
      w_(Eigen::VectorXd::Zero(dof)) {}

void VelocityConstrainedTask::solve(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                    const Eigen::Ref<const Eigen::VectorXd>& u_p,
                                    const Eigen::Ref<const Eigen::MatrixXd>& A,
                                    const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::VectorXd* phi,
                                    Eigen::Ref<Eigen::VectorXd> u) {
  pinv_a_.compute(A);
  pinv_a_.solve(v, x0_);          // A^+ v (eq 3.6)
  for (int i = 0; i < k_; ++i) {  // M = J P, row by row
    w_ = J.row(i).transpose();
    pinv_a_.project_to_null_space(w_, w_);
    M_.row(i) = w_.transpose();
  }
  pinv_m_.compute(M_);
  r_ = u_p;
  r_.noalias() -= J * x0_;
  pinv_m_.solve(r_, y_);  // eq 3.12, first term (M^+ = P M^+: it already meets A u = 0)
  u = x0_ + y_;
  if (phi == nullptr) return;
  pinv_m_.project_to_null_space(*phi, w_);
  pinv_a_.project_to_null_space(w_, w_);
  u += w_;
}

}  // namespace holotrack::control
