// The SQP's quasi-Newton model (sqp.hpp): B_0, its shift with the caller's plan, the Lagrangian's gradient change
// and Powell's damped BFGS update, kept in the QP's inverse factor too.
#include <cmath>

#include "holotrack/solvers/damped_bfgs.hpp"
#include "holotrack/solvers/sqp.hpp"

namespace holotrack::solvers {

void SqpSolver::set_initial_hessian(const Eigen::Ref<const Eigen::MatrixXd>& constant) {
  Q_ = constant;
  B0_ = constant;
  B0_.diagonal().array() += settings_.initial_hessian;
  reset_hessian();
}

// The stagewise model's start assembles to B_0 too (stagewise_hessian.hpp).
void SqpSolver::reset_hessian() noexcept {
  B_ = B0_;
  stagewise_.reset(settings_.initial_hessian);
  factor_current_ = false;
}

void SqpSolver::reset() noexcept {
  reset_hessian();
  for (DenseQp* qp : {&qp_, &elastic_qp_, &soc_qp_}) qp->forget_active_set();
}

void SqpSolver::shift_hessian(int block) noexcept {
  if (block <= 0 || block >= n_ || n_ % block != 0) return;
  factor_current_ = false;
  if (stagewise() && block == stagewise_.structure().block) {
    stagewise_.shift();  // B follows at the next solve's start
    return;
  }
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

// Powell's damped BFGS (damped_bfgs.hpp) of B and its factor; with stages, each stage's matrix with its own pair too
// (B is assembled from them at the next solve's start).
void SqpSolver::bfgs_update() {
  if (stagewise()) stagewise_.update(s_, G_, G_trial_, jac_, jac_trial_, lambda_, hjac_, hjac_trial_, mu_);
  if (!damped_bfgs_update(B_, s_, y_, Bs_, false)) return;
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
