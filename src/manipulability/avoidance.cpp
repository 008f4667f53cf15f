// Avoidance manipulability of an intermediate link (eqs 2.56-2.61, from [83]).
#include <Eigen/SVD>
#include <algorithm>
#include <limits>

#include "holotrack/error.hpp"
#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::manipulability {

namespace {

// The orthonormal basis V_0 of null(J_end): I - J_end^+ J_end = V_0 V_0^T (eq 2.56's projector).
// rank of J_end counts the singular values > max(k, n) eps sigma_max.
Eigen::MatrixXd null_basis(const Eigen::Ref<const Eigen::MatrixXd>& J_link,
                           const Eigen::Ref<const Eigen::MatrixXd>& J_end) {
  if (J_link.cols() != J_end.cols())
    throw Error({"", 0, "avoidance_matrix"}, "expected J_link and J_end with the same joints, got " +
                                                 std::to_string(J_link.cols()) + " and " +
                                                 std::to_string(J_end.cols()) + " columns");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J_end, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double tol = static_cast<double>(std::max(J_end.rows(), J_end.cols())) *
                     std::numeric_limits<double>::epsilon() * (s.size() > 0 ? s[0] : 0.0);
  Eigen::Index r = 0;
  while (r < s.size() && s[r] > tol) ++r;
  return svd.matrixV().rightCols(J_end.cols() - r);
}

}  // namespace

Eigen::MatrixXd avoidance_matrix(const Eigen::Ref<const Eigen::MatrixXd>& J_link,
                                 const Eigen::Ref<const Eigen::MatrixXd>& J_end) {
  const Eigen::MatrixXd V0 = null_basis(J_link, J_end);
  return (J_link * V0) * V0.transpose();  // M = J_Ai (I - J_Ae^+ J_Ae) (eq 2.60), no cancellation
}

AvoidanceManipulability avoidance_manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J_link,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& J_end) {
  const Eigen::MatrixXd V0 = null_basis(J_link, J_end);
  // M = (J_Ai V_0) V_0^T with orthonormal V_0: the singular values of M are those of J_Ai V_0
  // (m x dim null), padded with zeros; rank(M) <= dim null(J_Ae) holds structurally.
  const Eigen::MatrixXd A = J_link * V0;
  const Eigen::Index m = J_link.rows(), n = J_link.cols();
  AvoidanceManipulability a;
  a.singular_values = Eigen::VectorXd::Zero(std::min(m, n));
  if (A.size() > 0) {
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
    a.singular_values.head(s.size()) = s;
  }
  const double link_norm = J_link.size() > 0 ? Eigen::JacobiSVD<Eigen::MatrixXd>(J_link).singularValues()[0] : 0.0;
  a.rank_tolerance = static_cast<double>(std::max(m, n)) * std::numeric_limits<double>::epsilon() * link_norm;
  a.rank = static_cast<int>((a.singular_values.array() > a.rank_tolerance).count());
  return a;
}

}  // namespace holotrack::manipulability
