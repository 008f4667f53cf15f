#include "holotrack/solvers/stagewise_hessian.hpp"

#include "holotrack/solvers/damped_bfgs.hpp"

namespace holotrack::solvers {

StagewiseHessian::StagewiseHessian(const StageStructure& structure)
    : structure_(structure),
      N_(structure.stages > 0 && structure.block > 0 ? structure.stages : 0),
      b_(N_ > 0 ? structure.block : 0),
      B_(Eigen::MatrixXd::Zero(2 * b_, 2 * b_ * N_)),
      s_(2 * b_),
      y_(2 * b_),
      Bs_(2 * b_),
      v_(b_),
      sum_(b_, b_) {
  reset(mu_);
}

void StagewiseHessian::reset(double mu) noexcept {
  mu_ = mu;
  for (int k = 0; k < N_; ++k) restart_stage(k);
}

// B_k = diag(0, mu I) on (v_k, x_k); B_0 = mu I on z_0 = x_0.
void StagewiseHessian::restart_stage(int k) noexcept {
  auto B = B_.middleCols(k * 2 * b_, 2 * b_);
  B.setZero();
  (k == 0 ? B.topLeftCorner(b_, b_) : B.bottomRightCorner(b_, b_)).diagonal().setConstant(mu_);
}

// Powell's damped BFGS (damped_bfgs.hpp) on B_k's leading block. A stage whose matrix lost its semidefiniteness to
// cancellation restarts.
void StagewiseHessian::update_stage(int k, int size) noexcept {
  auto B = B_.block(0, k * 2 * b_, size, size);
  const auto s = s_.head(size);
  auto y = y_.head(size), Bs = Bs_.head(size);
  Bs.noalias() = B * s;
  // Negative curvature along s_k is kept out of the stage's (positive definite) matrix.
  if (!damped_bfgs_update(B, s, y, Bs, true)) return;
  if (!(B.diagonal().minCoeff() >= 0.0) || !B.allFinite()) restart_stage(k);
}

void StagewiseHessian::update(const Eigen::VectorXd& s, const Eigen::MatrixXd& G0, const Eigen::MatrixXd& G1,
                              const Eigen::MatrixXd& J0, const Eigen::MatrixXd& J1, const Eigen::VectorXd& lambda,
                              const Eigen::MatrixXd& H0, const Eigen::MatrixXd& H1,
                              const Eigen::VectorXd& mu) noexcept {
  const int b = b_, me = structure_.equalities, pe = structure_.inequalities;
  v_.setZero();
  // y -= (D1 - D0)' w over the block of rows `row`... and columns `col`... of a Jacobian D (swap D0, D1 to add).
  const auto subtract = [&](auto y, const Eigen::MatrixXd& D0, const Eigen::MatrixXd& D1, int row, int rows, int col,
                            const auto& w) {
    y.noalias() -= D1.block(row, col, rows, b).transpose() * w;
    y.noalias() += D0.block(row, col, rows, b).transpose() * w;
  };
  for (int k = 0; k < N_; ++k) {
    v_ += s.segment(k * b, b);
    s_.head(b) = v_;
    auto yv = y_.head(b);
    yv = G1.col(k) - G0.col(k);
    const auto lk = lambda.segment(k * me, me);
    const auto mk = mu.segment(k * pe, pe);
    // d/dv_k is block (k, 0) of a Jacobian, d/dx_k block (k, k) less block (k, 0); for k = 0, z_0 = v_0 = x_0.
    if (me > 0) subtract(yv, J0, J1, k * me, me, 0, lk);
    if (pe > 0) subtract(yv, H0, H1, k * pe, pe, 0, mk);
    if (k == 0) {
      update_stage(0, b);
      continue;
    }
    s_.tail(b) = s.segment(k * b, b);
    auto yx = y_.tail(b);
    yx.setZero();
    if (me > 0) {
      subtract(yx, J0, J1, k * me, me, k * b, lk);
      subtract(yx, J1, J0, k * me, me, 0, lk);
    }
    if (pe > 0) {
      subtract(yx, H0, H1, k * pe, pe, k * b, mk);
      subtract(yx, H1, H0, k * pe, pe, 0, mk);
    }
    update_stage(k, 2 * b);
  }
}

void StagewiseHessian::shift() noexcept {
  if (N_ < 2) return;
  const int b = b_, w = 2 * b_;
  // Stage 1 on x_1 with x_0 fixed: z_1 = (x_0 + x_1, x_1) moves by (d, d).
  const auto B1 = B_.middleCols(w, w);
  Eigen::Ref<Eigen::MatrixXd> B0 = B_.topLeftCorner(b, b);
  B0 = B1.topLeftCorner(b, b) + B1.topRightCorner(b, b) + B1.bottomLeftCorner(b, b) + B1.bottomRightCorner(b, b);
  for (int k = 1; k + 1 < N_; ++k) B_.middleCols(k * w, w) = B_.middleCols((k + 1) * w, w);
}

// Block (i, j) of E_k' B_k E_k is B_vv + [j = k] B_vx + [i = k] B_xv + [i = j = k] B_xx for i, j <= k, so block
// (i, j) of the sum, m = max(i, j), is sum_k>=m B_vv^k plus stage m's terms.
void StagewiseHessian::assemble(const Eigen::MatrixXd& Q, Eigen::MatrixXd& B) noexcept {
  const int b = b_;
  B = Q;
  sum_.setZero();
  for (int m = N_ - 1; m >= 0; --m) {
    const auto Bm = stage(m);
    sum_ += Bm.topLeftCorner(b, b);
    for (int j = 0; j < m; ++j) {
      B.block(m * b, j * b, b, b) += sum_ + Bm.bottomLeftCorner(b, b);
      B.block(j * b, m * b, b, b) += sum_ + Bm.topRightCorner(b, b);
    }
    B.block(m * b, m * b, b, b) +=
        sum_ + Bm.bottomLeftCorner(b, b) + Bm.topRightCorner(b, b) + Bm.bottomRightCorner(b, b);
  }
}

}  // namespace holotrack::solvers
