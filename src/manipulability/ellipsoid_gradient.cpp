// Gradients of the velocity ellipsoid's semi-axes: d sigma_i = u_i^T dJ v_i (index_gradients.hpp).
#include <limits>

#include "holotrack/manipulability/index_gradients.hpp"

namespace holotrack::manipulability {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

EllipsoidAxisGradient::EllipsoidAxisGradient(int rows, int cols)
    : rows_(rows),
      cols_(cols),
      svd_(three_rows() ? 0 : rows, three_rows() ? 0 : cols, Eigen::ComputeThinU | Eigen::ComputeThinV),
      tall_(Tall::Zero(three_rows() ? cols : 0, 3)),
      right_(Tall::Zero(three_rows() ? cols : 0, 3)),
      qr_(three_rows() ? cols : 0, 3),
      J_(Eigen::MatrixXd::Zero(three_rows() ? 0 : rows, three_rows() ? 0 : cols)),
      X_(Eigen::MatrixXd::Zero(rows, cols)) {}

bool EllipsoidAxisGradient::decompose(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                      const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                                      const Eigen::Ref<Eigen::VectorXd>& grad) {
  if (J.rows() != rows_ || J.cols() != cols_ || dJ.rows() != rows_ || dJ.cols() != cols_ * cols_ ||
      grad.size() != cols_)
    return false;
  if (rows_ > cols_ || rows_ == 0) return true;
  if (three_rows()) {
    tall_ = J.transpose();
    qr_.compute(tall_);  // J^T = Q R, so J = R^T Q1^T
    const Eigen::Matrix3d Rt = qr_.matrixQR().topRows<3>().triangularView<Eigen::Upper>().transpose();
    small_svd_.compute(Rt, Eigen::ComputeFullU | Eigen::ComputeFullV);  // R^T = U S W^T: J = U S (Q1 W)^T
    right_.setZero();
    right_.topRows<3>() = small_svd_.matrixV();
    qr_.householderQ().applyThisOnTheLeft(right_, householder_work_);  // V = Q [W; 0]
    return true;
  }
  J_ = J;
  svd_.compute(J_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  return true;
}

double EllipsoidAxisGradient::sigma(int i) const {
  return three_rows() ? small_svd_.singularValues()[i] : svd_.singularValues()[i];
}

void EllipsoidAxisGradient::add_outer(double scale, int i) {
  if (three_rows())
    X_.noalias() += (scale * small_svd_.matrixU().col(i)) * right_.col(i).transpose();
  else
    X_.noalias() += (scale * svd_.matrixU().col(i)) * svd_.matrixV().col(i).transpose();
}

double EllipsoidAxisGradient::min_semi_axis(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                            const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                                            Eigen::Ref<Eigen::VectorXd> grad) {
  if (!decompose(J, dJ, grad)) {
    grad.setConstant(kNaN);
    return kNaN;
  }
  grad.setZero();
  if (rows_ > cols_ || rows_ == 0) return 0.0;  // k > n: the ellipsoid is flat in k - n directions
  const int i = rows_ - 1;
  X_.setZero();
  add_outer(1.0, i);  // d sigma_k = u_k^T dJ v_k
  contract_derivatives(X_, dJ, grad);
  return sigma(i);
}

double EllipsoidAxisGradient::inverse_condition(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                                const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                                                Eigen::Ref<Eigen::VectorXd> grad) {
  if (!decompose(J, dJ, grad)) {
    grad.setConstant(kNaN);
    return kNaN;
  }
  grad.setZero();
  if (rows_ > cols_ || rows_ == 0) return 0.0;
  const int i = rows_ - 1;
  const double s_max = sigma(0), s_min = sigma(i);
  if (!(s_max > 0.0)) return 0.0;  // J = 0
  // d(s_min / s_max) = (d s_min s_max - s_min d s_max) / s_max^2
  X_.setZero();
  add_outer(1.0 / s_max, i);
  add_outer(-s_min / (s_max * s_max), 0);
  contract_derivatives(X_, dJ, grad);
  return s_min / s_max;
}

}  // namespace holotrack::manipulability
