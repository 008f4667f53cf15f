// Null-space manipulability after joint failures (eq 2.67, after Roberts & Maciejewski [66]).
#include <Eigen/SVD>
#include <algorithm>
#include <limits>
#include <vector>

#include "holotrack/error.hpp"
#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::manipulability {
namespace {

void check_failed(Eigen::Index n, std::span<const int> failed) {
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  for (const int i : failed) {
    if (i < 0 || i >= n)
      throw Error({"", 0, "failed_joints"},
                  "expected joint indices 0.." + std::to_string(n - 1) + ", got " + std::to_string(i));
    if (seen[static_cast<std::size_t>(i)])
      throw Error({"", 0, "failed_joints"}, "expected distinct joint indices, got " + std::to_string(i) + " twice");
    seen[static_cast<std::size_t>(i)] = true;
  }
}

}  // namespace

Eigen::MatrixXd remove_joint_columns(const Eigen::Ref<const Eigen::MatrixXd>& J, std::span<const int> failed) {
  check_failed(J.cols(), failed);
  Eigen::MatrixXd out(J.rows(), J.cols() - static_cast<Eigen::Index>(failed.size()));
  Eigen::Index c = 0;
  for (Eigen::Index j = 0; j < J.cols(); ++j)
    if (std::find(failed.begin(), failed.end(), static_cast<int>(j)) == failed.end()) out.col(c++) = J.col(j);
  return out;  // J_wrm
}

double null_space_manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J, std::span<const int> failed) {
  check_failed(J.cols(), failed);
  const Eigen::Index k = J.rows(), n = J.cols(), f = static_cast<Eigen::Index>(failed.size());
  if (f == 0) return 1.0;  // nothing lost: N_F is empty, det of the empty matrix
  if (k == 0) return 1.0;  // no task rows: nothing to lose
  if (k > n) return 0.0;   // the healthy arm has no full-rank J
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double tol = static_cast<double>(std::max(k, n)) * std::numeric_limits<double>::epsilon() * s[0];
  if (!(s[k - 1] > tol)) return 0.0;  // end-effector control already lost
  if (f > n - k) return 0.0;          // J_wrm has fewer columns than rows
  // N: orthonormal basis of null(J); N_F its rows of the failed joints; w_rm = sqrt(det(N_F N_F^T)).
  const auto N = svd.matrixV().rightCols(n - k);
  Eigen::MatrixXd NF(f, n - k);
  for (Eigen::Index r = 0; r < f; ++r) NF.row(r) = N.row(failed[static_cast<std::size_t>(r)]);
  // The product of the singular values of N_F = the cosines of the principal angles (eq 2.67 read as [66]).
  const double w_rm = Eigen::JacobiSVD<Eigen::MatrixXd>(NF).singularValues().prod();
  return std::clamp(w_rm, 0.0, 1.0);
}

}  // namespace holotrack::manipulability
