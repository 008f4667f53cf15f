// Yoshikawa manipulability w (eq 2.49), w^2 (eq 2.50) and their analytic gradients.
#include <cmath>
#include <limits>

#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::manipulability {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Below this pivot size J is rank-deficient to working precision: w would be rounding noise (~1e-14 ||J||^k).
double rank_tolerance(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  return static_cast<double>(J.cols()) * std::numeric_limits<double>::epsilon() * J.norm();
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
  volume = GramVolume(rows, dof);
  jacobian.setZero(6, dof);
  jacobian_derivatives.setZero(6, dof * dof);
}

double yoshikawa(const Eigen::Ref<const Eigen::MatrixXd>& J, ManipulabilityWorkspace& ws) {
  if (J.rows() > J.cols()) return 0.0;  // rank(J J^T) <= n < k
  if (J.rows() == 0) return 1.0;        // det of the empty matrix
  ws.resize(static_cast<int>(J.rows()), static_cast<int>(J.cols()));
  return ws.volume.compute_weighted(J, rank_tolerance(J), false);  // eq 2.49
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
  if (k > n) return 0.0;  // w == 0 identically
  if (k == 0) return 1.0;
  ws.resize(static_cast<int>(k), static_cast<int>(n));
  // w and G = w (J J^T)^-1 J = sign(det R) adj(R) Q^T from GramVolume's QR route (gram_volume.hpp).
  const double w = ws.volume.compute_weighted(J, rank_tolerance(J), true);
  // dw/dq_j = w trace((J J^T)^-1 dJ_j J^T) = <G, dJ_j>_F (eq 2.49 differentiated). Plain loops: the
  // columns have only k <= 6 entries, too short for Eigen's vectorized reductions to pay off.
  const double* g = ws.volume.tall_side_weights().data();  // G^T, n x k: G(r, c) = g[r * n + c]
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
