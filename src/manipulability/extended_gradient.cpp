// Extended manipulability w_em (eqs 2.62-2.66) with its exact gradient through J diag(p(q)) (index_gradients.hpp).
#include <cmath>
#include <limits>

#include "holotrack/manipulability/index_gradients.hpp"

namespace holotrack::manipulability {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

ExtendedManipulabilityGradient::ExtendedManipulabilityGradient(int rows, int cols)
    : rows_(rows),
      cols_(cols),
      volume_(rows, cols),
      J_em_(Eigen::MatrixXd::Zero(rows, cols)),
      X_(Eigen::MatrixXd::Zero(rows, cols)),
      p_(Eigen::VectorXd::Ones(cols)),
      dp_(Eigen::VectorXd::Zero(cols)) {}

void ExtendedManipulabilityGradient::penalty(double q, double lower, double upper, double& p, double& dp) {
  dp = 0.0;
  if (!std::isfinite(lower) || !std::isfinite(upper)) {  // a continuous joint: no limit to approach
    p = std::isnan(q) ? 0.0 : 1.0;
    return;
  }
  if (!(q > lower && q < upper)) {  // at or beyond a limit, a locked joint, or NaN
    p = 0.0;
    return;
  }
  const double a = upper - q, b = q - lower, range = upper - lower, mid = 2.0 * q - upper - lower;
  const double h = range * range * mid / (4.0 * a * a * b * b);  // eq 2.62 (corrected numerator)
  const double h_prime = range * range * (a * b + mid * mid) / (2.0 * a * a * a * b * b * b);  // dh/dq > 0
  const double s = 1.0 + std::abs(h);
  p = 1.0 / std::sqrt(s);  // eqs 2.63-2.64, the side towards the nearer limit = min(p-, p+)
  if (h != 0.0) dp = -(h > 0.0 ? 1.0 : -1.0) * h_prime / (2.0 * s * std::sqrt(s));
}

double ExtendedManipulabilityGradient::compute(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                               const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                                               const Eigen::Ref<const Eigen::VectorXd>& q,
                                               const Eigen::Ref<const Eigen::VectorXd>& lower,
                                               const Eigen::Ref<const Eigen::VectorXd>& upper,
                                               Eigen::Ref<Eigen::VectorXd> grad) {
  const int k = rows_, n = cols_;
  if (J.rows() != k || J.cols() != n || dJ.rows() != k || dJ.cols() != n * n || grad.size() != n || q.size() != n ||
      lower.size() != n || upper.size() != n) {
    grad.setConstant(kNaN);
    return kNaN;
  }
  grad.setZero();
  if (k > n || k == 0) return k == 0 ? 1.0 : 0.0;
  for (int i = 0; i < n; ++i) {
    penalty(q[i], lower[i], upper[i], p_[i], dp_[i]);
    J_em_.col(i) = p_[i] * J.col(i);  // eq 2.65, column i
  }
  const double tolerance = static_cast<double>(n) * std::numeric_limits<double>::epsilon() * J_em_.norm();
  const double w = volume_.compute_weighted(J_em_, tolerance, true);  // eq 2.66
  const Eigen::MatrixXd& Gt = volume_.tall_side_weights();            // G^T, n x k: dw_em = <G, dJ_em>
  for (int i = 0; i < n; ++i) X_.col(i) = p_[i] * Gt.row(i).transpose();
  contract_derivatives(X_, dJ, grad);                                       // <G diag(p), dJ_j>
  for (int j = 0; j < n; ++j) grad[j] += dp_[j] * Gt.row(j).dot(J.col(j));  // + p'_j <G_:j, J_:j>
  return w;
}

}  // namespace holotrack::manipulability
