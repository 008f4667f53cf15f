#pragma once
// Householder QR of small dense matrices (a few columns), written out: at these sizes Eigen's general
// HouseholderQR path costs more than the arithmetic. Same reflectors and signs as Eigen's
// householder_qr_inplace_unblocked, so results agree with Eigen's to rounding.
#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace holotrack::manipulability::detail {

// M (rows >= cols) in place: R on and above the diagonal, reflector k = [1; M(k+1.., k)] with coefficient tau[k],
// H_k = I - tau_k v_k v_k^T acting on rows k.., and M_in = Q R with Q = H_0 ... H_{cols-1}. No allocation.
inline void householder_qr(Eigen::MatrixXd& M, Eigen::VectorXd& tau) {
  const int rows = static_cast<int>(M.rows()), cols = static_cast<int>(M.cols());
  for (int k = 0; k < cols; ++k) {
    double* ck = M.col(k).data() + k;
    const int len = rows - k;
    double tail_sq = 0.0;
    for (int i = 1; i < len; ++i) tail_sq += ck[i] * ck[i];
    const double c0 = ck[0];
    double beta = c0, t = 0.0;
    if (tail_sq <= std::numeric_limits<double>::min()) {
      for (int i = 1; i < len; ++i) ck[i] = 0.0;
    } else {
      beta = std::sqrt(c0 * c0 + tail_sq);
      if (c0 >= 0.0) beta = -beta;
      const double denom = c0 - beta;
      for (int i = 1; i < len; ++i) ck[i] /= denom;
      t = (beta - c0) / beta;
    }
    tau[k] = t;
    ck[0] = beta;
    for (int j = k + 1; j < cols; ++j) {
      double* cj = M.col(j).data() + k;
      if (len == 1) {
        cj[0] *= 1.0 - t;
        continue;
      }
      if (t == 0.0) continue;
      double s = cj[0];
      for (int i = 1; i < len; ++i) s += ck[i] * cj[i];
      s *= t;
      cj[0] -= s;
      for (int i = 1; i < len; ++i) cj[i] -= s * ck[i];
    }
  }
}

// x <- H_k x on the rows k.. of the vector x (length M.rows()).
inline void apply_reflector(const Eigen::MatrixXd& qr, const Eigen::VectorXd& tau, int k, double* x) {
  const int len = static_cast<int>(qr.rows()) - k;
  const double* v = qr.col(k).data() + k;
  double* y = x + k;
  double s = y[0];
  for (int i = 1; i < len; ++i) s += v[i] * y[i];
  s *= tau[k];
  y[0] -= s;
  for (int i = 1; i < len; ++i) y[i] -= s * v[i];
}

// x <- Q x = H_0 ... H_{cols-1} x.
inline void apply_q(const Eigen::MatrixXd& qr, const Eigen::VectorXd& tau, double* x) {
  for (int k = static_cast<int>(qr.cols()) - 1; k >= 0; --k) apply_reflector(qr, tau, k, x);
}

}  // namespace holotrack::manipulability::detail
