// Null-space manipulability after joint failures w_rm = w(J_wrm) / w(J) (eq 2.67) and its gradient from two
// Yoshikawa gradients (index_gradients.hpp).
#include <algorithm>
#include <limits>

#include "holotrack/error.hpp"
#include "holotrack/manipulability/index_gradients.hpp"

namespace holotrack::manipulability {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<int> healthy_joints(int cols, std::span<const int> failed) {
  std::vector<bool> is_failed(static_cast<std::size_t>(std::max(cols, 0)), false);
  for (const int i : failed) {
    if (i < 0 || i >= cols)
      throw Error({"", 0, "failed_joints"},
                  "expected joint indices 0.." + std::to_string(cols - 1) + ", got " + std::to_string(i));
    if (is_failed[static_cast<std::size_t>(i)])
      throw Error({"", 0, "failed_joints"}, "expected distinct joint indices, got " + std::to_string(i) + " twice");
    is_failed[static_cast<std::size_t>(i)] = true;
  }
  std::vector<int> healthy;
  for (int i = 0; i < cols; ++i)
    if (!is_failed[static_cast<std::size_t>(i)]) healthy.push_back(i);
  return healthy;
}

double rank_tolerance(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  return static_cast<double>(J.cols()) * std::numeric_limits<double>::epsilon() * J.norm();
}

}  // namespace

NullSpaceManipulabilityGradient::NullSpaceManipulabilityGradient(int rows, int cols, std::span<const int> failed)
    : rows_(rows),
      cols_(cols),
      healthy_(healthy_joints(cols, failed)),
      full_(rows, cols),
      reduced_(rows, static_cast<int>(healthy_.size())),
      J_wrm_(Eigen::MatrixXd::Zero(rows, static_cast<Eigen::Index>(healthy_.size()))),
      X_(Eigen::MatrixXd::Zero(rows, cols)) {}

double NullSpaceManipulabilityGradient::compute(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                                const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                                                Eigen::Ref<Eigen::VectorXd> grad) {
  const int k = rows_, n = cols_, h = static_cast<int>(healthy_.size());
  if (J.rows() != k || J.cols() != n || dJ.rows() != k || dJ.cols() != n * n || grad.size() != n) {
    grad.setConstant(kNaN);
    return kNaN;
  }
  grad.setZero();
  if (h == n || k == 0) return 1.0;  // nothing lost
  if (k > h) return 0.0;             // J_wrm has fewer columns than rows (|F| > n - k), or k > n
  const double w = full_.compute_weighted(J, rank_tolerance(J), true);
  if (!(w > 0.0)) return 0.0;  // end-effector control already lost
  for (int c = 0; c < h; ++c) J_wrm_.col(c) = J.col(healthy_[static_cast<std::size_t>(c)]);
  const double w_wrm = reduced_.compute_weighted(J_wrm_, rank_tolerance(J_wrm_), true);
  const double w_rm = w_wrm / w;
  // dw_rm = (<G_wrm, dJ_wrm> - w_rm <G, dJ>) / w; tall_side_weights() hold G^T.
  X_.noalias() = (-w_rm / w) * full_.tall_side_weights().transpose();
  const Eigen::MatrixXd& Gr = reduced_.tall_side_weights();
  for (int c = 0; c < h; ++c) X_.col(healthy_[static_cast<std::size_t>(c)]) += (1.0 / w) * Gr.row(c).transpose();
  contract_derivatives(X_, dJ, grad);
  return w_rm;
}

}  // namespace holotrack::manipulability
