// The SQP's quasi-Newton model (sqp.hpp): B_0, its shift with the caller's plan, the Lagrangian's gradient change
// and Powell's damped BFGS update, kept in the QP's inverse factor too.
#include <cmath>

#include "holotrack/solvers/sqp.hpp"

namespace holotrack::solvers {

void SqpSolver::set_initial_hessian(const Eigen::Ref<const Eigen::MatrixXd>& constant) {
  B0_ = constant;
  B0_.diagonal().array() += settings_.initial_hessian;
  reset_hessian();
}

void SqpSolver::reset_hessian() noexcept {
  B_ = B0_;
  factor_current_ = false;
}

void SqpSolver::shift_hessian(int block) noexcept {
  if (block <= 0 || block >= n_ || n_ % block != 0) return;
  factor_current_ = false;
  const int stages = n_ / block;
  for (int j = 0; j + 1 < stages; ++j)
    for (int k = 0; k + 1 < stages; ++k)
      B_.block(k * block, j * block, block, block) = B_.block((k + 1) * block, (j + 1) * block, block, block);
  const int last = (stages - 1) * block;
  for (int k = 0; k + 1 < stages; ++k) {
    B_.block(last, k * block, block, block).setZero();
    B_.block(k * block, last, block, block).setZero();
  }
}

// y = grad L(x+) - grad L(x), L = f - lambda'c - mu'h with the QP's multipliers (DenseQp's signs; the constant rows'
// terms cancel). In the elastic mode the Lagrangian of f + rho/2 |c|^2: lambda = -rho (J d + c), and mu with the
// pull's share -rho_h (h_i + H_i d) for a relaxed row.
void SqpSolver::lagrangian_change() {
  y_ = grad_trial_ - grad_;
  if (m_ > 0) {
    y_.noalias() -= jac_trial_.transpose() * lambda_;
    y_.noalias() += jac_.transpose() * lambda_;
  }
  if (p_ > 0) {
    y_.noalias() -= hjac_trial_.transpose() * mu_;
    y_.noalias() += hjac_.transpose() * mu_;
  }
}

// Powell's damped BFGS (Nocedal & Wright, Procedure 18.2): B stays positive definite.
void SqpSolver::bfgs_update() {
  const double sBs = s_.dot(Bs_);
  // A step too short to carry curvature information (line-search failure) would only add roundoff.
  if (!(sBs > 1e-14 * B_.diagonal().maxCoeff() * s_.squaredNorm()) || s_.lpNorm<Eigen::Infinity>() < 1e-13) return;
  double sy = s_.dot(y_);
  if (sy < 0.2 * sBs) {
    const double theta = 0.8 * sBs / (sBs - sy);
    y_ = theta * y_ + (1.0 - theta) * Bs_;
    sy = s_.dot(y_);
  }
  if (!(sy > 1e-300) || !y_.allFinite()) return;
  const double inv_sy = 1.0 / sy, inv_sBs = 1.0 / sBs;
  for (int j = 0; j < n_; ++j) B_.col(j) += (y_[j] * inv_sy) * y_ - (Bs_[j] * inv_sBs) * Bs_;  // no temporary
  // Cancellation can still cost definiteness after many updates: a non-positive diagonal restarts.
  if (!(B_.diagonal().minCoeff() > 0.0) || !B_.allFinite()) {
    reset_hessian();
    return;
  }
  if (factor_current_) {
    factor_current_ = factor_.bfgs_update(s_, y_);  // the same (damped) pair
    ++updates_since_factor_;
  }
}

}  // namespace holotrack::solvers
