// Yoshikawa manipulability w (eq 2.49), w^2 (eq 2.50) and their analytic gradients.
#include <cmath>
#include <limits>

#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::manipulability {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Householder QR of J^T = Q R in place into ws.qr / ws.tau (dgeqr2; k <= 6 columns are too few for
// a blocked or library QR to pay off). A column that is already triangular gets tau = 0 (H = I).
void householder_qr(const Eigen::Ref<const Eigen::MatrixXd>& J, ManipulabilityWorkspace& ws) {
  const Eigen::Index k = J.rows(), n = J.cols();
  ws.qr = J.transpose();
  for (Eigen::Index i = 0; i < k; ++i) {
    double* a = ws.qr.col(i).data();
    double tail = 0.0;
    for (Eigen::Index r = i + 1; r < n; ++r) tail += a[r] * a[r];
    if (tail == 0.0) {
      ws.tau[i] = 0.0;
      continue;
    }
    const double alpha = a[i], norm = std::sqrt(alpha * alpha + tail);
    const double beta = alpha >= 0.0 ? -norm : norm;  // |alpha - beta| >= norm > 0: no cancellation
    ws.tau[i] = (beta - alpha) / beta;
    const double scale = 1.0 / (alpha - beta);
    for (Eigen::Index r = i + 1; r < n; ++r) a[r] *= scale;
    a[i] = beta;
    for (Eigen::Index c = i + 1; c < k; ++c) {  // H_i on the remaining columns
      double* b = ws.qr.col(c).data();
      double dot = b[i];
      for (Eigen::Index r = i + 1; r < n; ++r) dot += a[r] * b[r];
      dot *= ws.tau[i];
      b[i] -= dot;
      for (Eigen::Index r = i + 1; r < n; ++r) b[r] -= dot * a[r];
    }
  }
}

// X <- Q X = H_0 H_1 ... H_{k-1} X for X n x k.
void apply_q(const ManipulabilityWorkspace& ws, Eigen::Index k, Eigen::MatrixXd& X) {
  const Eigen::Index n = X.rows();
  for (Eigen::Index i = k - 1; i >= 0; --i) {
    if (ws.tau[i] == 0.0) continue;
    const double* v = ws.qr.col(i).data();
    for (Eigen::Index c = 0; c < X.cols(); ++c) {
      double* x = X.col(c).data();
      double dot = x[i];
      for (Eigen::Index r = i + 1; r < n; ++r) dot += v[r] * x[r];
      dot *= ws.tau[i];
      x[i] -= dot;
      for (Eigen::Index r = i + 1; r < n; ++r) x[r] -= dot * v[r];
    }
  }
}

// QR of J^T; w = |prod R_ii| (J J^T = R^T R), 0 below the rounding level. k <= n.
double factor(const Eigen::Ref<const Eigen::MatrixXd>& J, ManipulabilityWorkspace& ws) {
  const Eigen::Index k = J.rows(), n = J.cols();
  householder_qr(J, ws);
  const double tol = static_cast<double>(n) * kEps * J.norm();
  double w = 1.0;
  for (Eigen::Index i = 0; i < k; ++i) {
    const double r = std::abs(ws.qr(i, i));
    if (!(r > tol)) return 0.0;  // rank-deficient to working precision (also J = 0)
    w *= r;
  }
  return w;
}

// ws.adjugate = adj(R) = det(R) R^-1 for the upper-triangular R, without any division.
// Column j of R^-1: x_j = 1/R_jj, x_i = -(sum_{l>i} R_il x_l) / R_ii. With y_i = x_i prod_{m=i..j} R_mm:
// y_j = 1, y_i = -sum_{l=i+1..j} R_il y_l prod_{m=i+1..l-1} R_mm, and adj_ij = y_i prod_{m<i} R_mm prod_{m>j} R_mm.
void adjugate_upper(const Eigen::Ref<const Eigen::MatrixXd>& R, Eigen::Index k, ManipulabilityWorkspace& ws) {
  auto& adj = ws.adjugate;
  adj.setZero();
  for (Eigen::Index j = 0; j < k; ++j) {
    adj(j, j) = 1.0;
    for (Eigen::Index i = j - 1; i >= 0; --i) {
      double sum = 0.0, d = 1.0;
      for (Eigen::Index l = i + 1; l <= j; ++l) {
        sum += R(i, l) * adj(l, j) * d;
        d *= R(l, l);
      }
      adj(i, j) = -sum;
    }
    double after = 1.0;  // prod_{m>j} R_mm
    for (Eigen::Index m = j + 1; m < k; ++m) after *= R(m, m);
    double before = 1.0;  // prod_{m<i} R_mm
    for (Eigen::Index i = 0; i <= j; ++i) {
      adj(i, j) *= before * after;
      before *= R(i, i);
    }
  }
}

bool sizes_ok(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
              const Eigen::Ref<Eigen::VectorXd>& grad) {
  const Eigen::Index n = J.cols();
  return dJ.rows() == J.rows() && dJ.cols() == n * n && grad.size() == n;
}

}  // namespace

void ManipulabilityWorkspace::resize(int rows, int dof) {
  if (rows == rows_ && dof == dof_) return;
  rows_ = rows;
  dof_ = dof;
  qr.setZero(dof, rows);
  tau.setZero(rows);
  adjugate.setZero(rows, rows);
  gradient_weights_t.setZero(dof, rows);
  jacobian.setZero(6, dof);
  jacobian_derivatives.setZero(6, dof * dof);
}

double yoshikawa(const Eigen::Ref<const Eigen::MatrixXd>& J, ManipulabilityWorkspace& ws) {
  if (J.rows() > J.cols()) return 0.0;  // rank(J J^T) <= n < k
  if (J.rows() == 0) return 1.0;        // det of the empty matrix
  ws.resize(static_cast<int>(J.rows()), static_cast<int>(J.cols()));
  return factor(J, ws);  // eq 2.49
}

double yoshikawa(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  ManipulabilityWorkspace ws;
  return yoshikawa(J, ws);
}

double yoshikawa_squared(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  const double w = yoshikawa(J);
  return w * w;  // eq 2.50
}

double yoshikawa_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::MatrixXd>& dJ,
                               Eigen::Ref<Eigen::VectorXd> grad, ManipulabilityWorkspace& ws) {
  if (!sizes_ok(J, dJ, grad)) {  // a programming error: loud, but no throw in the hot path
    grad.setConstant(kNaN);
    return kNaN;
  }
  const Eigen::Index k = J.rows(), n = J.cols();
  grad.setZero();
  if (k > n) return 0.0;   // w == 0 identically
  if (k == 0) return 1.0;
  ws.resize(static_cast<int>(k), static_cast<int>(n));
  const double w = factor(J, ws);
  const auto R = ws.qr.topRows(k);  // upper triangle
  adjugate_upper(R, k, ws);
  double sign = 1.0;  // sign(det R), +1 at det R = 0 (the side the limit is taken from)
  for (Eigen::Index i = 0; i < k; ++i)
    if (R(i, i) < 0.0) sign = -sign;
  // G^T = sign Q [adj(R)^T; 0], so G = w (J J^T)^-1 J = w R^-1 Q^T.
  auto& gt = ws.gradient_weights_t;
  gt.setZero();
  gt.topRows(k) = sign * ws.adjugate.transpose();
  apply_q(ws, k, gt);
  // dw/dq_j = w trace((J J^T)^-1 dJ_j J^T) = <G, dJ_j>_F (eq 2.49 differentiated). Plain loops: the
  // columns have only k <= 6 entries, too short for Eigen's vectorized reductions to pay off.
  const double* g = gt.data();  // G(r, c) = g[r * n + c]
  const Eigen::Index stride = dJ.outerStride();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* d = dJ.data() + j * n * stride;
    double sum = 0.0;
    for (Eigen::Index c = 0; c < n; ++c)
      for (Eigen::Index r = 0; r < k; ++r) sum += g[r * n + c] * d[c * stride + r];
    grad[j] = sum;
  }
  return w;
}

double yoshikawa_squared_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                       const Eigen::Ref<const Eigen::MatrixXd>& dJ, Eigen::Ref<Eigen::VectorXd> grad,
                                       ManipulabilityWorkspace& ws) {
  const double w = yoshikawa_with_gradient(J, dJ, grad, ws);
  grad *= 2.0 * w;  // d(w^2)/dq = 2 w dw/dq (eq 2.50)
  return w * w;
}

}  // namespace holotrack::manipulability
