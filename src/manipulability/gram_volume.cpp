#include "holotrack/manipulability/gram_volume.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "small_householder.hpp"

namespace holotrack::manipulability {

GramVolume::GramVolume(int rows, int cols)
    : wide_(rows <= cols),
      small_(std::min(rows, cols)),
      big_(std::max(rows, cols)),
      qr_(Eigen::MatrixXd::Zero(big_, small_)),
      tau_(Eigen::VectorXd::Zero(small_)),
      q1_t_(Eigen::MatrixXd::Zero(small_, big_)),
      q1_(Eigen::MatrixXd::Zero(big_, small_)),
      dual_(Eigen::MatrixXd::Zero(rows, cols)) {}

double GramVolume::compute(const Eigen::Ref<const Eigen::MatrixXd>& J, bool with_dual) {
  if (wide_ && small_ == 3) {
    // Position-only tasks: a closed-form 3 x 3 Gram matrix, when it is well away from singular.
    // Written out with fixed-size 3-vectors: Eigen's dynamic-size product paths cost more than the arithmetic.
    const Eigen::Index cols = J.cols();
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    for (Eigen::Index c = 0; c < cols; ++c) {
      const Eigen::Vector3d x = J.col(c);
      G.noalias() += x * x.transpose();
    }
    const double det = G.determinant();
    const double scale = G.trace() / 3.0;
    if (det > 1e-3 * scale * scale * scale) {  // cond(G) <~ 1e3: w exact to ~1e-13 relative
      if (with_dual) {  // X = (J J^T)^-1 J
        const Eigen::Matrix3d G_inv = G.inverse();
        for (Eigen::Index c = 0; c < cols; ++c) {
          const Eigen::Vector3d x = J.col(c);
          dual_.col(c) = G_inv * x;
        }
      }
      return std::sqrt(det);
    }
  }
  if (wide_) qr_ = J.transpose();
  else qr_ = J;
  detail::householder_qr(qr_, tau_);
  const auto& R = qr_;
  double w = 1.0;
  for (int i = 0; i < small_; ++i) w *= std::abs(R(i, i));  // sqrt(det(R^T R))
  if (!with_dual) return w;
  if (w == 0.0 || !std::isfinite(w)) {
    dual_.setZero();
    return std::isfinite(w) ? w : 0.0;
  }
  q1_.setZero();
  q1_.topRows(small_).setIdentity();
  for (int c = 0; c < small_; ++c) detail::apply_q(qr_, tau_, q1_.col(c).data());  // Q1 = Q [I; 0]
  q1_t_ = q1_.transpose();
  // R Y = Q1^T by back substitution (small_ <= 6 rows in practice).
  for (int i = small_ - 1; i >= 0; --i) {
    for (int l = i + 1; l < small_; ++l) q1_t_.row(i) -= R(i, l) * q1_t_.row(l);
    q1_t_.row(i) /= R(i, i);
  }
  if (wide_) dual_ = q1_t_;              // X = (J J^T)^-1 J = R^-1 Q1^T
  else dual_ = q1_t_.transpose();        // X = J (J^T J)^-1 = Q1 R^-T
  return w;
}

}  // namespace holotrack::manipulability
