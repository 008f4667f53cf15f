// Avoidance manipulability as ||M_i||_F^2, M_i = J_Ai (I - J_e^+ J_e) (eq 2.60), and its gradient
// (index_gradients.hpp).
#include <limits>

#include "holotrack/manipulability/index_gradients.hpp"

namespace holotrack::manipulability {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

AvoidanceGradient::AvoidanceGradient(int link_rows, int end_rows, int cols)
    : link_rows_(link_rows),
      end_rows_(end_rows),
      cols_(cols),
      gram_(end_rows),
      gram_matrix_(Eigen::MatrixXd::Zero(end_rows, end_rows)),
      Y_(Eigen::MatrixXd::Zero(end_rows, cols)),
      M_(Eigen::MatrixXd::Zero(link_rows, cols)),
      link_weight_(Eigen::MatrixXd::Zero(link_rows, cols)),
      end_weight_(Eigen::MatrixXd::Zero(end_rows, cols)),
      small_(Eigen::MatrixXd::Zero(link_rows, end_rows)),
      work_(Eigen::VectorXd::Zero(cols)) {}

double AvoidanceGradient::compute(const Eigen::Ref<const Eigen::MatrixXd>& J_link,
                                  const Eigen::Ref<const Eigen::MatrixXd>& dJ_link,
                                  const Eigen::Ref<const Eigen::MatrixXd>& J_end,
                                  const Eigen::Ref<const Eigen::MatrixXd>& dJ_end, Eigen::Ref<Eigen::VectorXd> grad) {
  const int m = link_rows_, k = end_rows_, n = cols_;
  if (J_link.rows() != m || J_link.cols() != n || dJ_link.rows() != m || dJ_link.cols() != n * n || J_end.rows() != k ||
      J_end.cols() != n || dJ_end.rows() != k || dJ_end.cols() != n * n || grad.size() != n) {
    grad.setConstant(kNaN);
    return kNaN;
  }
  grad.setZero();
  if (k > n) return 0.0;  // J_e cannot have full row rank
  gram_matrix_.noalias() = J_end * J_end.transpose();
  gram_.compute(gram_matrix_);
  if (gram_.info() != Eigen::Success) return 0.0;
  const auto L = gram_.matrixL();
  const double d_min = L.nestedExpression().diagonal().minCoeff(), d_max = L.nestedExpression().diagonal().maxCoeff();
  if (!(d_min > 1e-7 * d_max)) return 0.0;  // cond(J_e) > 1e7: rank-deficient to working precision of J_e J_e^T
  Y_ = J_end;
  gram_.solveInPlace(Y_);                      // Y = (J_e J_e^T)^-1 J_e = (J_e^+)^T
  small_.noalias() = J_link * Y_.transpose();  // J_Ai J_e^+
  M_ = J_link;
  M_.noalias() -= small_ * J_end;  // M_i = J_Ai - J_Ai J_e^+ J_e (eq 2.60)
  const double a = M_.squaredNorm();
  link_weight_ = 2.0 * M_;  // 2 <M_i, dJ_Ai>
  contract_derivatives(link_weight_, dJ_link, grad);
  end_weight_.noalias() = -2.0 * small_.transpose() * M_;  // -2 <Y J_Ai^T M_i, dJ_e>, Y J_Ai^T = (J_Ai J_e^+)^T
  contract_derivatives(end_weight_, dJ_end, work_);
  grad += work_;
  return a;
}

}  // namespace holotrack::manipulability
