#include "holotrack/manipulability/constrained.hpp"

#include <algorithm>
#include <cmath>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "small_householder.hpp"

namespace holotrack::manipulability {
using detail::apply_q;
using detail::householder_qr;

ConstrainedJacobian::ConstrainedJacobian(const model::Robot& robot, const model::PointOnLink& tip,
                                         const task::HolonomicConstraint& constraint, bool position_only)
    : robot_(&robot),
      n_(robot.dof()),
      b_(constraint.frame()),
      m_(constraint.rows()),
      k_(position_only ? 3 : 6),
      tip_(tip),
      constraint_point_(constraint.point),
      frame_b_origin_(robot.point_on_frame("F_b", constraint.frame(), Eigen::Vector3d::Zero())),
      D_(constraint.D),
      Je_(kinematics::Matrix6X::Zero(6, n_)),
      Jc_(kinematics::Matrix6X::Zero(6, n_)),
      Jb_(kinematics::Matrix6X::Zero(6, n_)),
      twist_derivatives_(kinematics::Matrix6X::Zero(6, n_)),
      W_(Eigen::MatrixXd::Zero(m_, 6)),
      A_(Eigen::MatrixXd::Zero(m_, b_)),
      dA_(Eigen::MatrixXd::Zero(m_, n_ * b_)),
      Z_(Eigen::MatrixXd::Zero(b_, b_ - m_)),
      Jr_(Eigen::MatrixXd::Zero(k_, n_ - m_)),
      M_(Eigen::MatrixXd::Zero(m_, b_)),
      pinv_(Eigen::MatrixXd::Zero(b_, m_)),
      JeP_(Eigen::MatrixXd::Zero(k_, m_)),
      Xe_(Eigen::MatrixXd::Zero(k_, n_)),
      Xc_(Eigen::MatrixXd::Zero(6, b_)),
      dAv_(Eigen::MatrixXd::Zero(m_, n_)),
      unit_m_(Eigen::VectorXd::Zero(m_)),
      unit_b_(Eigen::VectorXd::Zero(b_)),
      contraction_(Eigen::VectorXd::Zero(n_)),
      qr_(Eigen::MatrixXd::Zero(b_, m_)),
      tau_(Eigen::VectorXd::Zero(m_)),
      y_work_(Eigen::VectorXd::Zero(b_)),
      vol_b_(k_, b_),
      vol_r_(k_, n_ - m_),
      grad_w_b_(Eigen::VectorXd::Zero(n_)),
      grad_w_r_(Eigen::VectorXd::Zero(n_)) {}

void ConstrainedJacobian::compute(const kinematics::Workspace& kin, Level level) {
  const model::Robot& robot = *robot_;
  kinematics::point_jacobian(robot, kin, constraint_point_, Jc_);
  // A = D Phi_cb J_b (eq 2.43): D acts on the twist of F_c expressed in F_c.
  const Eigen::Matrix3d Rc_t = kinematics::point_rotation(kin, constraint_point_).transpose();
  W_.leftCols<3>().noalias() = D_.leftCols<3>() * Rc_t;
  W_.rightCols<3>().noalias() = D_.rightCols<3>() * Rc_t;
  A_.noalias() = W_ * Jc_.leftCols(b_);
  if (level == Level::ConstraintRows) return;

  kinematics::point_jacobian(robot, kin, tip_, Je_);
  kinematics::point_jacobian(robot, kin, frame_b_origin_, Jb_);
  // Z: the last b-m columns of Q in A^T = Q R, Q = H_0 ... H_{m-1}.
  qr_ = A_.transpose();
  householder_qr(qr_, tau_);
  double r_min = INFINITY, r_max = 0.0;
  for (int i = 0; i < m_; ++i) {
    r_min = std::min(r_min, std::abs(qr_(i, i)));
    r_max = std::max(r_max, std::abs(qr_(i, i)));
  }
  conditioning_ = r_max > 0.0 ? r_min / r_max : 0.0;
  Z_.setZero();
  Z_.bottomRows(b_ - m_).setIdentity();
  for (int col = 0; col < b_ - m_; ++col) apply_q(qr_, tau_, Z_.col(col).data());

  const bool with_gradients = level >= Level::Gradients;
  const auto Jb_sel = Jb_.topRows(k_).leftCols(b_);
  w_b_ = vol_b_.compute(Jb_sel, with_gradients);  // eq 2.68 with S of eq 4.1 when position-only
  const auto Je_sel = Je_.topRows(k_);
  Jr_.leftCols(b_ - m_).noalias() = Je_sel.leftCols(b_) * Z_;  // eq 2.48, J_e1 Z
  Jr_.rightCols(n_ - b_) = Je_sel.rightCols(n_ - b_);          // J_e2
  w_r_ = vol_r_.compute(Jr_, with_gradients);                  // eq 2.69
  if (!with_gradients) return;
  compute_gradients(kin);
  if (level != Level::Everything) return;
  for (int c = 0; c < b_; ++c) {  // column c of every dA/dq_j is (dA/dq_j) e_c
    unit_b_.setZero();
    unit_b_[c] = 1.0;
    constraint_rows_derivative_times(kin, unit_b_, dAv_);
    for (int j = 0; j < n_; ++j) dA_.col(j * b_ + c) = dAv_.col(j);
  }
}

void ConstrainedJacobian::compute_outboard(const kinematics::Workspace& kin, Level level) {
  // Everything of F_c and F_b (J_c, A, its QR and Z, J_b, w_b and its gradient, A^+) depends on joints 1..b only.
  kinematics::point_jacobian(*robot_, kin, tip_, Je_);
  const bool with_gradients = level >= Level::Gradients;
  const auto Je_sel = Je_.topRows(k_);
  Jr_.leftCols(b_ - m_).noalias() = Je_sel.leftCols(b_) * Z_;  // eq 2.48, J_e1 Z
  Jr_.rightCols(n_ - b_) = Je_sel.rightCols(n_ - b_);          // J_e2
  w_r_ = vol_r_.compute(Jr_, with_gradients);                  // eq 2.69
  if (with_gradients) compute_gradient_w_r(kin);
}

void ConstrainedJacobian::compute_gradients(const kinematics::Workspace& kin) {
  const model::Robot& robot = *robot_;
  // dw_b/dq_j = w_b <X_b, dJ_b/dq_j> (gram_volume.hpp): one contraction of F_b's kinematic Hessian.
  kinematics::contract_jacobian_derivatives(robot, Jb_, vol_b_.dual(), contraction_);
  grad_w_b_ = w_b_ * contraction_;
  for (int r = 0; r < m_; ++r) {  // A^+, column by column
    unit_m_.setZero();
    unit_m_[r] = 1.0;
    apply_pseudoinverse(unit_m_, pinv_.col(r));
  }
  compute_gradient_w_r(kin);
}

void ConstrainedJacobian::compute_gradient_w_r(const kinematics::Workspace& kin) {
  const model::Robot& robot = *robot_;

  // dw_r/dq_j = w_r <X, dJ_r>, dJ_r = [dJe1 Z + Je1 dZ, dJe2], with the smooth basis moving as
  // dZ = dP Z = -A^+ dA Z (the part along null(A) drops out of w_r). Folded into inner products:
  //   <X1, dJe1 Z> = <Y, dJe1>,  <X1, Je1 dZ> = -<M, dA>   (Y = X1 Z^T, M = A^+T Je1^T Y),
  // and, with dA/dq_j = W dJc/dq_j - [j < b revolute] W blkdiag([z_j]x, [z_j]x) J_c,
  //   <M, dA/dq_j> = <W^T M, dJc/dq_j> - tr(blkdiag([z_j]x, [z_j]x) P),  P = J_c M^T W (6 x 6),
  // so every term is a contraction of a kinematic Hessian (tip and F_c) plus a 3-vector per joint.
  const auto X1 = vol_r_.dual().leftCols(b_ - m_);
  const auto Je1 = Je_.topRows(k_).leftCols(b_);
  Xe_.leftCols(b_).noalias() = X1 * Z_.transpose();  // Y
  Xe_.rightCols(n_ - b_) = vol_r_.dual().rightCols(n_ - b_);
  JeP_.noalias() = Je1 * pinv_;                        // k x m
  M_.noalias() = JeP_.transpose() * Xe_.leftCols(b_);  // M = (Je1 A^+)^T Y
  Xc_.noalias() = W_.transpose() * M_;

  kinematics::contract_jacobian_derivatives(robot, Je_, Xe_, grad_w_r_);
  kinematics::contract_jacobian_derivatives(robot, Jc_, Xc_, contraction_);
  grad_w_r_ -= contraction_;
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> JcMt(6, m_);  // fixed capacity (m < 6): no allocation
  JcMt.noalias() = Jc_.leftCols(b_) * M_.transpose();
  Eigen::Matrix<double, 6, 6> P;
  P.noalias() = JcMt * W_;
  const Eigen::Matrix3d Q = P.topLeftCorner<3, 3>() + P.bottomRightCorner<3, 3>();
  // tr([z]x Q) = z . (Q_12 - Q_21, Q_20 - Q_02, Q_01 - Q_10)
  const Eigen::Vector3d q_vee(Q(1, 2) - Q(2, 1), Q(2, 0) - Q(0, 2), Q(0, 1) - Q(1, 0));
  for (int j = 0; j < b_; ++j)
    if (robot.joint(j).type == model::JointType::Revolute) grad_w_r_[j] += kin.base_axis.col(j).dot(q_vee);
  grad_w_r_ *= w_r_;
}

void ConstrainedJacobian::constraint_rows_derivative_times(const kinematics::Workspace& kin,
                                                           const Eigen::Ref<const Eigen::VectorXd>& v,
                                                           Eigen::Ref<Eigen::MatrixXd> out) const {
  // dA/dq_j = D d(blkdiag(Rc^T))/dq_j J_c + D blkdiag(Rc^T) dJ_c/dq_j, with dRc^T/dq_j = -Rc^T [z_j]x (j < b):
  // (dA/dq_j) v = W ((dJ_c/dq_j) v - [j < b revolute] [z_j x t_v; z_j x t_w]),  t = J_c v.
  const model::Robot& robot = *robot_;
  kinematics::jacobian_derivatives_times(robot, Jc_, v, twist_derivatives_);
  Eigen::Matrix<double, 6, 1> t;
  t.noalias() = Jc_.leftCols(b_) * v;
  for (int j = 0; j < b_; ++j) {
    if (robot.joint(j).type != model::JointType::Revolute) continue;
    const Eigen::Vector3d z = kin.base_axis.col(j);
    twist_derivatives_.col(j).head<3>() -= z.cross(t.head<3>());
    twist_derivatives_.col(j).tail<3>() -= z.cross(t.tail<3>());
  }
  out.noalias() = W_ * twist_derivatives_;
}

void ConstrainedJacobian::apply_pseudoinverse(const Eigen::Ref<const Eigen::VectorXd>& y,
                                              Eigen::Ref<Eigen::VectorXd> x) const {
  // A = [R^T 0] Q^T, so the minimum-norm solution is x = Q [R^-T y; 0]; a vanishing pivot drops its row.
  const auto& R = qr_;
  const double tol = 1e-12 * std::max(1.0, R.diagonal().cwiseAbs().maxCoeff());
  y_work_.setZero();
  for (int i = 0; i < m_; ++i) {
    double s = y[i];
    for (int l = 0; l < i; ++l) s -= R(l, i) * y_work_[l];
    y_work_[i] = std::abs(R(i, i)) > tol ? s / R(i, i) : 0.0;
  }
  apply_q(qr_, tau_, y_work_.data());
  x = y_work_;
}

}  // namespace holotrack::manipulability
