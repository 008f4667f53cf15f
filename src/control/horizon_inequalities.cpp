// The receding-horizon SQP's distance inequalities (HorizonProblem::inequalities, h_k,i = d_i(theta_k+1) - d_s >= 0;
// none without enforced obstacles): their QP rows, relaxation, merit term, multipliers and best point
// (docs/methods.md, "Receding-horizon SQP"). The solve loop is in horizon_control.cpp.
#include "holotrack/control/horizon_control.hpp"

#include <algorithm>
#include <limits>

namespace holotrack::control {

double HorizonSqpController::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& grad, Eigen::VectorXd& c, Eigen::MatrixXd& jac,
                                      Eigen::VectorXd& h, Eigen::MatrixXd& h_jac) noexcept {
  return ni_ > 0 ? nlp_.evaluate(x, grad, c, jac, h, h_jac) : nlp_.evaluate(x, grad, c, jac);
}

double HorizonSqpController::inequality_violation(const Eigen::VectorXd& h) const noexcept {
  return ni_ > 0 ? std::max(0.0, -h.minCoeff()) : 0.0;
}

double HorizonSqpController::inequality_violation_sum(const Eigen::VectorXd& h) const noexcept {
  return ni_ > 0 ? (-h).cwiseMax(0.0).sum() : 0.0;
}

void HorizonSqpController::inequality_rows() noexcept {
  ineq_relaxed_ = false;
  qp_rows_.bottomRows(ni_) = h_jac_;
  d_row_lower_.tail(ni_) = -h_;
  d_row_upper_.tail(ni_).setConstant(std::numeric_limits<double>::infinity());
}

// As solvers::SqpSolver: h + H d >= min(h, 0) (d = 0 meets it), and 0.5 rho_h (h_i + H_i d)^2, rho_h = 1e3 rho, for
// every violated h_i in the elastic QP's objective (H_elastic_, g_elastic_), ahead of the equalities.
bool HorizonSqpController::relax_inequality_rows() noexcept {
  if (!(h_.minCoeff() < 0.0)) return false;
  const double rho_h = 1e3 * elastic_weight;
  for (int i = 0; i < ni_; ++i) {
    if (h_[i] >= 0.0) continue;
    H_elastic_.noalias() += rho_h * h_jac_.row(i).transpose() * h_jac_.row(i);
    g_elastic_.noalias() += (rho_h * h_[i]) * h_jac_.row(i).transpose();
  }
  d_row_lower_.tail(ni_) = -h_.cwiseMax(0.0);
  ineq_relaxed_ = true;
  return true;
}

// pi sum max(0, -h_i), pi = max(1.1 |mu|_inf, (pi + 1.1 |mu|_inf) / 2) from the rows' multipliers (at least rho_h
// once relaxed, the pull's weight); the derivative along d is the linearised violation after the step minus today's.
void HorizonSqpController::add_inequality_merit(double& merit, double& slope) noexcept {
  const solvers::DenseQp& qp = elastic_ ? elastic_qp_ : qp_;
  const double mu_max = qp.row_multipliers().tail(ni_).lpNorm<Eigen::Infinity>();
  ineq_penalty_ = std::max(1.1 * mu_max, 0.5 * (ineq_penalty_ + 1.1 * mu_max));
  if (ineq_relaxed_) ineq_penalty_ = std::max(ineq_penalty_, 1e3 * elastic_weight);
  double now = 0.0, after = 0.0;
  for (int i = 0; i < ni_; ++i) {
    const double hd = h_jac_.row(i).dot(d_);
    now += std::max(0.0, -h_[i]);
    after += std::max(0.0, -(h_[i] + hd));
  }
  merit += ineq_penalty_ * now;
  slope += ineq_penalty_ * (after - now);
}

// The inequality rows' share of grad L = grad f - J' lambda - H' mu (DenseQp's signs; qp_ holds the multipliers).
void HorizonSqpController::inequality_lagrangian_change() noexcept {
  const auto mu = qp_.row_multipliers().tail(ni_);
  y_.noalias() -= h_jac_trial_.transpose() * mu;
  y_.noalias() += h_jac_.transpose() * mu;
}

// In the elastic mode the Lagrangian of f + rho/2 |c|^2 with the rows: lambda = -rho (J d + c) for the equalities and
// the elastic QP's row multipliers (with the pull's share, -rho_h (h_i + H_i d), for a relaxed row) for h. Its
// curvature (rho c_i grad^2 c_i - mu_i grad^2 h_i) is what B + rho J'J lacks where the obstacle blocks the path:
// without the update the iterations zigzag along the active distance (100 iterations a step on examples/obstacle.yaml).
void HorizonSqpController::elastic_bfgs_update() noexcept {
  lambda_elastic_.noalias() = jac_ * d_;
  lambda_elastic_ += c_;
  lambda_elastic_ *= -elastic_weight;
  mu_elastic_ = elastic_qp_.row_multipliers().tail(ni_);
  if (ineq_relaxed_)
    for (int i = 0; i < ni_; ++i)
      if (h_[i] < 0.0) mu_elastic_[i] -= 1e3 * elastic_weight * (h_[i] + h_jac_.row(i).dot(d_));
  s_ = x_trial_ - x_;
  y_ = grad_trial_ - grad_;
  y_.noalias() -= jac_trial_.transpose() * lambda_elastic_;
  y_.noalias() += jac_.transpose() * lambda_elastic_;
  y_.noalias() -= h_jac_trial_.transpose() * mu_elastic_;
  y_.noalias() += h_jac_.transpose() * mu_elastic_;
  Bs_.noalias() = B_ * s_;
  bfgs_update();
}

// As solvers::SqpSolver: with distance inequalities the first elastic iteration of a step restarts the quasi-Newton
// model, which then learns the elastic Lagrangian (elastic_bfgs_update) instead of carrying O(1) multipliers' curvature
// into it. True when the QP must be solved again with the fresh B.
bool HorizonSqpController::restart_for_elastic() noexcept {
  if (ni_ == 0 || elastic_restarted_) return false;
  elastic_restarted_ = true;
  reset_hessian();
  return true;
}

// The inequalities are hard: an iterate that violates them less than the best so far (within the tolerance: ties
// go to the later one) becomes the best.
void HorizonSqpController::keep_best() noexcept {
  const double tol = settings_.tolerance, ineq = inequality_violation(h_);
  if (std::max(ineq, tol) <= std::max(best_ineq_, tol)) {
    best_x_ = x_;
    best_ineq_ = ineq;
  }
}

void HorizonSqpController::restore_best(double& f) noexcept {
  const double tol = settings_.tolerance;
  if (std::max(best_ineq_, tol) >= std::max(inequality_violation(h_), tol)) return;
  x_ = best_x_;
  f = evaluate(x_, grad_, c_, jac_, h_, h_jac_);
}

}  // namespace holotrack::control
