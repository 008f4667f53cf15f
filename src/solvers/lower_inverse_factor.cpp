#include "holotrack/solvers/lower_inverse_factor.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace holotrack::solvers {

LowerInverseFactor::LowerInverseFactor(int n_max) : n_max_(n_max) {
  if (n_max < 1) throw std::invalid_argument("LowerInverseFactor: need n_max >= 1");
  F_ = Eigen::MatrixXd::Zero(n_max, n_max + 1);
  work_ = Eigen::MatrixXd::Zero(n_max, n_max);
  z_ = Eigen::VectorXd::Zero(n_max + 1);
}

bool cholesky_inverse_transpose(Eigen::Ref<Eigen::MatrixXd> L, Eigen::Ref<Eigen::MatrixXd> W) noexcept {
  const int n = int(L.rows());
  const double singular = 16.0 * n * std::numeric_limits<double>::epsilon() * L.diagonal().maxCoeff();
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L);  // in place, reads and writes the lower triangle
  // A NaN anywhere in B's lower triangle reaches the diagonal of the rows after it, and minCoeff may skip it.
  if (llt.info() != Eigen::Success || !L.diagonal().allFinite() ||
      !(L.diagonal().array().square().minCoeff() > singular))
    return false;
  W.triangularView<Eigen::StrictlyLower>().setZero();
  W.triangularView<Eigen::Upper>() = L.transpose();
  for (int k = 0; k < n; ++k) {
    W(k, k) = 1.0 / W(k, k);
    W.col(k).head(k) *= -W(k, k);
    for (int j = k + 1; j < n; ++j) {
      const double t = W(k, j);
      W(k, j) = 0.0;
      W.col(j).head(k + 1) += t * W.col(k).head(k + 1);
    }
  }
  return true;
}

// P B P = L L' (P reverses the order), W = L^-T in F's place, then F = P W P.
bool LowerInverseFactor::factorise(const Eigen::Ref<const Eigen::MatrixXd>& B) noexcept {
  const int n = int(B.rows());
  if (n < 1 || n > n_max_ || B.cols() != n) return false;
  n_ = n;
  auto L = work_.topLeftCorner(n, n);
  L = B.reverse();
  auto W = F_.topLeftCorner(n, n);
  if (!cholesky_inverse_transpose(L, W)) return false;
  W.reverseInPlace();  // F(i, j) = W(n-1-i, n-1-j)
  return true;
}

// Columns (a, b) <- (c a + s b, c b - s a) over rows first_row..n-1 (the rows above are zero in both).
void LowerInverseFactor::rotate_columns(int a, int b, int first_row, double c, double s) noexcept {
  double* fa = F_.col(a).data();
  double* fb = F_.col(b).data();
  for (int i = first_row; i < n_; ++i) {
    const double va = fa[i], vb = fb[i];
    fa[i] = c * va + s * vb;
    fb[i] = c * vb - s * va;
  }
}

bool LowerInverseFactor::bfgs_update(const Eigen::Ref<const Eigen::VectorXd>& s,
                                     const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
  const int n = n_;
  const double sy = s.dot(y);
  if (n < 1 || s.size() != n || y.size() != n || !(sy > 0.0) || !std::isfinite(sy)) return false;
  const double rho = 1.0 / sy;
  auto z = z_.head(n + 1);
  z.head(n).noalias() = F_.topLeftCorner(n, n).transpose() * y;
  z.head(n) *= -rho;
  z[n] = std::sqrt(rho);
  F_.col(n).head(n).setZero();
  // Fold z into z_0 from the bottom: columns (k-1, k); column k-1 is still F's (rows >= k-1), column k has
  // picked up rows >= k-1. [F, 0] becomes lower Hessenberg.
  for (int k = n; k >= 1; --k) {
    if (z[k] == 0.0) continue;
    const double h = std::hypot(z[k - 1], z[k]);
    const double c = z[k - 1] / h, sn = z[k] / h;
    z[k - 1] = h;
    z[k] = 0.0;
    rotate_columns(k - 1, k, k - 1, c, sn);
  }
  F_.col(0).head(n) += z[0] * s;  // the rank-one term, now s (|z| e_1)'
  // Clear the superdiagonal (k, k+1) with columns (k, k+1), rows >= k; column n ends at zero.
  for (int k = 0; k < n; ++k) {
    const double a = F_(k, k), b = F_(k, k + 1);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    rotate_columns(k, k + 1, k, a / h, b / h);
    F_(k, k) = h;
    F_(k, k + 1) = 0.0;
  }
  const auto diagonal = F_.topLeftCorner(n, n).diagonal();
  return diagonal.allFinite() && diagonal.cwiseAbs().minCoeff() > 0.0;
}

}  // namespace holotrack::solvers
