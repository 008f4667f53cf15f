#include "holotrack/manipulability/gram_volume.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "small_householder.hpp"

namespace holotrack::manipulability {
namespace {

// adj = adj(R) = det(R) R^-1 for the upper-triangular k x k R (the top of qr), without any division.
// Column j of R^-1: x_j = 1/R_jj, x_i = -(sum_{l>i} R_il x_l) / R_ii. With y_i = x_i prod_{m=i..j} R_mm:
// y_j = 1, y_i = -sum_{l=i+1..j} R_il y_l prod_{m=i+1..l-1} R_mm, and adj_ij = y_i prod_{m<i} R_mm prod_{m>j} R_mm.
void adjugate_upper(const Eigen::MatrixXd& R, int k, Eigen::MatrixXd& adj) {
  adj.setZero();
  for (int j = 0; j < k; ++j) {
    adj(j, j) = 1.0;
    for (int i = j - 1; i >= 0; --i) {
      double sum = 0.0, d = 1.0;
      for (int l = i + 1; l <= j; ++l) {
        sum += R(i, l) * adj(l, j) * d;
        d *= R(l, l);
      }
      adj(i, j) = -sum;
    }
    double after = 1.0;  // prod_{m>j} R_mm
    for (int m = j + 1; m < k; ++m) after *= R(m, m);
    double before = 1.0;  // prod_{m<i} R_mm
    for (int i = 0; i <= j; ++i) {
      adj(i, j) *= before * after;
      before *= R(i, i);
    }
  }
}

}  // namespace

GramVolume::GramVolume(int rows, int cols)
    : wide_(rows <= cols),
      small_(std::min(rows, cols)),
      big_(std::max(rows, cols)),
      qr_(Eigen::MatrixXd::Zero(big_, small_)),
      tau_(Eigen::VectorXd::Zero(small_)),
      adjugate_(Eigen::MatrixXd::Zero(small_, small_)),
      q1_adj_(Eigen::MatrixXd::Zero(big_, small_)),
      dual_(Eigen::MatrixXd::Zero(rows, cols)) {}

double GramVolume::factor(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  if (wide_)
    qr_ = J.transpose();
  else
    qr_ = J;
  detail::householder_qr(qr_, tau_);
  double w = 1.0;
  for (int i = 0; i < small_; ++i) w *= std::abs(qr_(i, i));  // sqrt(det(R^T R))
  return w;
}

void GramVolume::weights() {
  // M = Q [R; 0]: for wide J (M = J^T), G = w (J J^T)^-1 J = w R^-1 Q1^T = sign(det R) adj(R) Q1^T; for tall J
  // (M = J), G = w J (J^T J)^-1 = Q1 (w R^-T) = the transpose of the same product. Q1 adj^T = Q [adj^T; 0].
  adjugate_upper(qr_, small_, adjugate_);
  double sign = 1.0;  // sign(det R), +1 at det R = 0 (the side the limit is taken from)
  for (int i = 0; i < small_; ++i)
    if (qr_(i, i) < 0.0) sign = -sign;
  q1_adj_.setZero();
  q1_adj_.topRows(small_) = sign * adjugate_.transpose();
  for (int c = 0; c < small_; ++c) detail::apply_q(qr_, tau_, q1_adj_.col(c).data());
}

double GramVolume::compute_weighted(const Eigen::Ref<const Eigen::MatrixXd>& J, double rank_tolerance,
                                    bool with_weights) {
  factor(J);
  double w = 1.0;
  bool deficient = false;  // some pivot at or below the tolerance (also NaN): w = 0, never NaN
  for (int i = 0; i < small_; ++i) {
    const double r = std::abs(qr_(i, i));
    if (!(r > rank_tolerance))
      deficient = true;
    else
      w *= r;
  }
  if (with_weights) weights();  // from the adjugate, whatever w is
  return deficient ? 0.0 : w;
}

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
      if (with_dual) {                         // X = (J J^T)^-1 J
        const Eigen::Matrix3d G_inv = G.inverse();
        for (Eigen::Index c = 0; c < cols; ++c) {
          const Eigen::Vector3d x = J.col(c);
          dual_.col(c) = G_inv * x;
        }
      }
      return std::sqrt(det);
    }
  }
  const double w = factor(J);
  if (!with_dual) return w;
  if (w == 0.0 || !std::isfinite(w)) {
    dual_.setZero();
    return std::isfinite(w) ? w : 0.0;
  }
  weights();
  const double inv_w = 1.0 / w;  // X = G / w
  if (wide_)
    dual_ = inv_w * q1_adj_.transpose();
  else
    dual_ = inv_w * q1_adj_;
  return w;
}

}  // namespace holotrack::manipulability
