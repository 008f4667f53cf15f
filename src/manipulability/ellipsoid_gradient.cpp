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
      svd_(rows, cols, Eigen::ComputeThinU | Eigen::ComputeThinV),
      J_(Eigen::MatrixXd::Zero(rows, cols)),
      X_(Eigen::MatrixXd::Zero(rows, cols)) {}

bool EllipsoidAxisGradient::decompose(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                                      const Eigen::Ref<Eigen::VectorXd>& grad) {
  if (J.rows() != rows_ || J.cols() != cols_ || dJ.rows() != rows_ || dJ.cols() != cols_ * cols_ || grad.size() != cols_)
    return false;
  J_ = J;
  svd_.compute(J_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  return true;
}

double EllipsoidAxisGradient::min_semi_axis(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                            const Eigen::Ref<const Eigen::MatrixXd>& dJ, Eigen::Ref<Eigen::VectorXd> grad) {
  if (!decompose(J, dJ, grad)) {
    grad.setConstant(kNaN);
    return kNaN;
  }
  grad.setZero();
  if (rows_ > cols_ || rows_ == 0) return 0.0;  // k > n: the ellipsoid is flat in k - n directions
  const int i = rows_ - 1;
  X_.noalias() = svd_.matrixU().col(i) * svd_.matrixV().col(i).transpose();  // d sigma_k = u_k^T dJ v_k
  contract_derivatives(X_, dJ, grad);
  return svd_.singularValues()[i];
}

double EllipsoidAxisGradient::inverse_condition(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                                const Eigen::Ref<const Eigen::MatrixXd>& dJ, Eigen::Ref<Eigen::VectorXd> grad) {
  if (!decompose(J, dJ, grad)) {
    grad.setConstant(kNaN);
    return kNaN;
  }
  grad.setZero();
  if (rows_ > cols_ || rows_ == 0) return 0.0;
  const int i = rows_ - 1;
  const double s_max = svd_.singularValues()[0], s_min = svd_.singularValues()[i];
  if (!(s_max > 0.0)) return 0.0;  // J = 0
  // d(s_min / s_max) = (d s_min s_max - s_min d s_max) / s_max^2
  X_.noalias() = (1.0 / s_max) * svd_.matrixU().col(i) * svd_.matrixV().col(i).transpose();
  X_.noalias() -= (s_min / (s_max * s_max)) * svd_.matrixU().col(0) * svd_.matrixV().col(0).transpose();
  contract_derivatives(X_, dJ, grad);
  return s_min / s_max;
}

}  // namespace holotrack::manipulability
