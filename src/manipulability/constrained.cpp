#include "holotrack/manipulability/constrained.hpp"

#include <algorithm>
#include <cmath>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::manipulability {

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
      dJe_(kinematics::Matrix6X::Zero(6, n_ * n_)),
      Jc_(kinematics::Matrix6X::Zero(6, n_)),
      dJc_(kinematics::Matrix6X::Zero(6, n_ * n_)),
      Jb_(kinematics::Matrix6X::Zero(6, n_)),
      dJb_(kinematics::Matrix6X::Zero(6, n_ * n_)),
      W_(Eigen::MatrixXd::Zero(m_, 6)),
      Wz_(Eigen::MatrixXd::Zero(m_, 6)),
      A_(Eigen::MatrixXd::Zero(m_, b_)),
      dA_(Eigen::MatrixXd::Zero(m_, n_ * b_)),
      Z_(Eigen::MatrixXd::Zero(b_, b_ - m_)),
      Jr_(Eigen::MatrixXd::Zero(k_, n_ - m_)),
      Y_(Eigen::MatrixXd::Zero(k_, b_)),
      K_(Eigen::MatrixXd::Zero(b_, b_ - m_)),
      M_(Eigen::MatrixXd::Zero(m_, b_)),
      pinv_(Eigen::MatrixXd::Zero(b_, m_)),
      unit_m_(Eigen::VectorXd::Zero(m_)),
      tmp_mb_(Eigen::MatrixXd::Zero(m_, b_ - m_)),
      qr_(b_, m_),
      y_work_(Eigen::VectorXd::Zero(b_)),
      vol_b_(k_, b_),
      vol_r_(k_, n_ - m_),
      grad_w_b_(Eigen::VectorXd::Zero(n_)),
      grad_w_r_(Eigen::VectorXd::Zero(n_)) {}

void ConstrainedJacobian::compute(const kinematics::Workspace& kin, bool with_gradients) {
  const model::Robot& robot = *robot_;
  kinematics::point_jacobian(robot, kin, tip_, Je_);
  kinematics::point_jacobian(robot, kin, constraint_point_, Jc_);
  kinematics::point_jacobian(robot, kin, frame_b_origin_, Jb_);

  // A = D Phi_cb J_b (eq 2.43): D acts on the twist of F_c expressed in F_c.
  const Eigen::Matrix3d Rc_t = kinematics::point_rotation(kin, constraint_point_).transpose();
  W_.leftCols<3>().noalias() = D_.leftCols<3>() * Rc_t;
  W_.rightCols<3>().noalias() = D_.rightCols<3>() * Rc_t;
  A_.noalias() = W_ * Jc_.leftCols(b_);

  // Z: the last b-m columns of Q in A^T = Q R.
  qr_.compute(A_.transpose());
  const auto& R = qr_.matrixQR();
  double r_min = INFINITY, r_max = 0.0;
  for (int i = 0; i < m_; ++i) {
    r_min = std::min(r_min, std::abs(R(i, i)));
    r_max = std::max(r_max, std::abs(R(i, i)));
  }
  conditioning_ = r_max > 0.0 ? r_min / r_max : 0.0;
  Z_.setZero();
  Z_.bottomRows(b_ - m_).setIdentity();
  apply_q(Z_);

  const auto Jb_sel = Jb_.topRows(k_).leftCols(b_);
  w_b_ = vol_b_.compute(Jb_sel, with_gradients);  // eq 2.68 with S of eq 4.1 when position-only
  const auto Je_sel = Je_.topRows(k_);
  Jr_.leftCols(b_ - m_).noalias() = Je_sel.leftCols(b_) * Z_;  // eq 2.48, J_e1 Z
  Jr_.rightCols(n_ - b_) = Je_sel.rightCols(n_ - b_);           // J_e2
  w_r_ = vol_r_.compute(Jr_, with_gradients);                     // eq 2.69
  if (!with_gradients) return;

  // The products that do not depend on j (see the gradient loop below).
  const auto X1 = vol_r_.dual().leftCols(b_ - m_);
  Y_.noalias() = X1 * Z_.transpose();
  K_.noalias() = Je_sel.leftCols(b_).transpose() * X1;
  for (int r = 0; r < m_; ++r) {
    unit_m_.setZero();
    unit_m_[r] = 1.0;
    apply_pseudoinverse(unit_m_, pinv_.col(r));
  }
  tmp_mb_.noalias() = pinv_.transpose() * K_;
  M_.noalias() = tmp_mb_ * Z_.transpose();

  kinematics::point_jacobian_derivatives(robot, kin, tip_, dJe_);
  kinematics::point_jacobian_derivatives(robot, kin, constraint_point_, dJc_);
  kinematics::point_jacobian_derivatives(robot, kin, frame_b_origin_, dJb_);
  for (int j = 0; j < n_; ++j) {
    grad_w_b_[j] = vol_b_.derivative(w_b_, dJb_.middleCols(j * n_, n_).topRows(k_).leftCols(b_));
    auto dA = dA_.middleCols(j * b_, b_);
    if (j < b_) {
      // dA/dq_j = D d(blkdiag(Rc^T))/dq_j J_c + D blkdiag(Rc^T) dJ_c/dq_j, with dRc^T/dq_j = -Rc^T [z_j]x.
      dA.noalias() = W_ * dJc_.middleCols(j * n_, b_);
      if (robot.joint(j).type == model::JointType::Revolute) {
        const Eigen::Matrix3d zx = kinematics::skew(kin.base_axis.col(j));
        Wz_.leftCols<3>().noalias() = W_.leftCols<3>() * zx;
        Wz_.rightCols<3>().noalias() = W_.rightCols<3>() * zx;
        dA.noalias() -= Wz_ * Jc_.leftCols(b_);
      }
    } else {
      dA.setZero();
    }
    // dw_r/dq_j = w_r <X, dJ_r>, dJ_r = [dJe1 Z + Je1 dZ, dJe2], with the smooth basis moving as
    // dZ = dP Z = -A^+ dA Z (the part along null(A) drops out of w_r). Folded into inner products:
    // <X1, dJe1 Z> = <Y, dJe1>, <X1, Je1 dZ> = -<M, dA> (Y = X1 Z^T, M = A^+T Je1^T X1 Z^T).
    const auto dJe_sel = dJe_.middleCols(j * n_, n_).topRows(k_);
    const double inner = Y_.cwiseProduct(dJe_sel.leftCols(b_)).sum() - M_.cwiseProduct(dA).sum() +
                         vol_r_.dual().rightCols(n_ - b_).cwiseProduct(dJe_sel.rightCols(n_ - b_)).sum();
    grad_w_r_[j] = w_r_ * inner;
  }
}

template <typename Matrix>
void ConstrainedJacobian::apply_q(Matrix& x) const {
  // x <- Q x with Q = H_0 ... H_{m-1}, H_k = I - tau_k v_k v_k^T, v_k = [1; essential part below R_kk].
  const auto& qr = qr_.matrixQR();
  const auto& tau = qr_.hCoeffs();
  for (int k = m_ - 1; k >= 0; --k) {
    const int len = b_ - k;
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      double dot = x(k, c);
      for (int i = 1; i < len; ++i) dot += qr(k + i, k) * x(k + i, c);
      dot *= tau[k];
      x(k, c) -= dot;
      for (int i = 1; i < len; ++i) x(k + i, c) -= dot * qr(k + i, k);
    }
  }
}

void ConstrainedJacobian::apply_pseudoinverse(const Eigen::Ref<const Eigen::VectorXd>& y,
                                              Eigen::Ref<Eigen::VectorXd> x) const {
  // A = [R^T 0] Q^T, so the minimum-norm solution is x = Q [R^-T y; 0]; a vanishing pivot drops its row.
  const auto& R = qr_.matrixQR();
  const double tol = 1e-12 * std::max(1.0, R.diagonal().cwiseAbs().maxCoeff());
  y_work_.setZero();
  for (int i = 0; i < m_; ++i) {
    double s = y[i];
    for (int l = 0; l < i; ++l) s -= R(l, i) * y_work_[l];
    y_work_[i] = std::abs(R(i, i)) > tol ? s / R(i, i) : 0.0;
  }
  apply_q(y_work_);
  x = y_work_;
}

}  // namespace holotrack::manipulability
