#include "holotrack/solvers/sqp.hpp"

#include <Eigen/Cholesky>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>

namespace holotrack::solvers {

const char* to_string(SqpStatus status) noexcept {
  switch (status) {
    case SqpStatus::Converged: return "converged";
    case SqpStatus::Infeasible: return "infeasible";
    case SqpStatus::MaxIterations: return "max_iterations";
    case SqpStatus::TimeLimit: return "time_limit";
    case SqpStatus::Failed: return "failed";
  }
  return "unknown";
}

SqpSolver::SqpSolver(int variables, int equalities, SqpSolverSettings settings, int inequalities)
    : n_(variables),
      m_(equalities),
      p_(std::max(inequalities, 0)),
      settings_(settings),
      qp_(variables, equalities, p_),
      soc_qp_(variables, equalities, p_),
      B_(Eigen::MatrixXd::Identity(n_, n_) * settings.initial_hessian),
      H_qp_(n_, n_),
      H_elastic_(n_, n_),
      jac_(m_, n_),
      jac_trial_(m_, n_),
      empty_rows_(0, n_),
      grad_(n_), grad_trial_(n_), c_(m_), c_trial_(m_), x_trial_(n_), d_(n_), d_lower_(n_), d_upper_(n_),
      g_elastic_(n_), neg_c_(m_), lambda_(Eigen::VectorXd::Zero(m_)), lambda_bounds_(Eigen::VectorXd::Zero(n_)),
      best_x_(n_), jd_(m_), grad_lag_(n_), grad_lag_trial_(n_), y_(n_), Bs_(n_), empty_vec_(0),
      best_c_(Eigen::VectorXd::Zero(m_)), c_result_(Eigen::VectorXd::Zero(m_)),
      penalties_(Eigen::VectorXd::Zero(m_)),
      h_(Eigen::VectorXd::Zero(p_)), h_trial_(Eigen::VectorXd::Zero(p_)), row_lower_(Eigen::VectorXd::Zero(p_)),
      row_upper_(Eigen::VectorXd::Constant(p_, std::numeric_limits<double>::infinity())), mu_(Eigen::VectorXd::Zero(p_)),
      ineq_penalties_(Eigen::VectorXd::Zero(p_)), hd_(Eigen::VectorXd::Zero(p_)),
      hjac_(Eigen::MatrixXd::Zero(p_, n_)), hjac_trial_(Eigen::MatrixXd::Zero(p_, n_)),
      identity_(Eigen::MatrixXd::Identity(n_, n_)),
      soc_zero_(Eigen::VectorXd::Zero(n_)), soc_step_(n_), soc_bounds_lower_(n_), soc_bounds_upper_(n_),
      F_(Eigen::MatrixXd::Identity(n_, n_)), llt_work_(Eigen::MatrixXd::Zero(n_, n_)),
      Fy_(Eigen::VectorXd::Zero(n_)), FBs_(Eigen::VectorXd::Zero(n_)), w_(Eigen::VectorXd::Zero(n_)),
      history_{Eigen::VectorXd::Zero(n_), Eigen::VectorXd::Zero(n_), Eigen::VectorXd::Zero(n_)} {
  // The main QP sees only data this solver has checked (finite evaluations, B and F finite): skip its O(n^2)
  // finiteness scan. The correction's QP keeps it (its data is a trial point's).
  qp_.settings().check_finite = false;
  qp_.settings().compute_residuals = false;  // the iteration reads only the status, the step and the multipliers
  soc_qp_.settings().compute_residuals = false;
}

bool SqpSolver::refactor() noexcept {
  // Directions with no curvature (a joint that moves neither the objective nor the equalities) leave
  // B nearly singular after many updates: the QP sees B + delta I with delta = 1e-9 max(B_ii).
  delta_ = 1e-9 * std::max(B_.diagonal().maxCoeff(), 1e-12);
  llt_work_.triangularView<Eigen::Lower>() = B_;
  llt_work_.diagonal().array() += delta_;
  const double max_diagonal = llt_work_.diagonal().maxCoeff();
  Eigen::Ref<Eigen::MatrixXd> L(llt_work_);
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L);  // in place, reads the lower triangle
  factor_valid_ = false;
  if (llt.info() != Eigen::Success) return false;
  // The same singularity test as DenseQp's own factorisation.
  if (llt_work_.diagonal().array().square().minCoeff() <= 16.0 * n_ * std::numeric_limits<double>::epsilon() * max_diagonal)
    return false;
  F_.setIdentity();
  llt_work_.triangularView<Eigen::Lower>().transpose().solveInPlace(F_);  // F = L^-T
  factor_valid_ = F_.allFinite();
  updates_since_factor_ = 0;
  return factor_valid_;
}

void SqpSolver::reset_hessian() noexcept {
  B_ = Eigen::MatrixXd::Identity(n_, n_) * settings_.initial_hessian;
  hessian_fresh_ = true;
  factor_valid_ = false;
  contiguous_ = 0;
}

void SqpSolver::predict_start(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper,
                              Eigen::Ref<Eigen::VectorXd> x) {
  // A control loop's solutions are samples of a smooth curve: extrapolating the last ones lands nearer the new
  // solution than the last one does (O(T^3) instead of O(T) away), which saves an SQP iteration or two.
  // "Continues" allows a difference of 1e-8 relative: a caller replaying recorded loop states passes the
  // recorded command, which matches this solver's own result to its tolerance, not bit for bit.
  const bool continues =
      contiguous_ > 0 && (x - history_[0]).lpNorm<Eigen::Infinity>() <= 1e-8 * (1.0 + history_[0].lpNorm<Eigen::Infinity>());
  if (!continues) {
    contiguous_ = 0;
    return;
  }
  if (!settings_.extrapolate_start || contiguous_ < 2) return;
  if (contiguous_ >= 3) x = 3.0 * history_[0] - 3.0 * history_[1] + history_[2];
  else x = 2.0 * history_[0] - history_[1];
  x = x.cwiseMax(lower).cwiseMin(upper);
}

void SqpSolver::bfgs_update(const Eigen::VectorXd& s, const Eigen::VectorXd& y_raw, bool Bs_ready) {
  // Powell's damped BFGS keeps B positive definite (Nocedal & Wright, Procedure 18.2).
  if (hessian_fresh_) {  // scale B_0 = (y'y / s'y) I before the first update (Nocedal & Wright eq 6.20)
    const double sy0 = s.dot(y_raw), yy = y_raw.squaredNorm();
    if (sy0 > 1e-300 && yy > 1e-300) B_ = Eigen::MatrixXd::Identity(n_, n_) * (yy / sy0);
    hessian_fresh_ = false;
    factor_valid_ = false;
    Bs_ready = false;
  }
  if (!Bs_ready) Bs_.noalias() = B_ * s;
  const double sBs = s.dot(Bs_);
  // A step too short to carry curvature information (line-search failure) would only add roundoff.
  if (!(sBs > 1e-14 * B_.diagonal().maxCoeff() * s.squaredNorm()) || s.lpNorm<Eigen::Infinity>() < 1e-13) return;
  double sy = s.dot(y_raw);
  y_ = y_raw;
  if (sy < 0.2 * sBs) {
    const double theta = 0.8 * sBs / (sBs - sy);
    y_ = theta * y_raw + (1.0 - theta) * Bs_;
    sy = s.dot(y_);
  }
  if (!(sy > 1e-300) || !y_.allFinite()) return;
  const double inv_sy = 1.0 / sy, inv_sBs = 1.0 / sBs;
  if (factor_valid_) {
    // With F F' = H^-1 (H = B + delta I, L = F^-T), H+ = L+ L+' for L+ = L + (y / sqrt(s'y) - L v) v', v = L's / |L's|
    // (v'v = 1, so L v v' L' = H s s' H / s'Hs). By Sherman-Morrison, with F L' = I and F'H = L':
    //   F+ = L+^-T = F - s w',  w = (F'y / sqrt(s'y) - F'Hs / sqrt(s'Hs)) / sqrt(s'y).
    // H is the shifted matrix the QP sees; the shift's own share of the update, O(delta), is dropped until the
    // next refactorisation.
    w_ = Bs_ + delta_ * s;  // H s
    const double sHs = sBs + delta_ * s.squaredNorm(), root_sy = std::sqrt(sy);
    Fy_.noalias() = F_.transpose() * y_;
    FBs_.noalias() = F_.transpose() * w_;
    w_ = (Fy_ / root_sy - FBs_ / std::sqrt(sHs)) / root_sy;
    if (w_.allFinite()) {
      F_.noalias() -= s * w_.transpose();
      ++updates_since_factor_;
    } else {
      factor_valid_ = false;  // refactorised before the next QP (which trusts F to be finite)
    }
  }
  for (int j = 0; j < n_; ++j)  // rank-two update, column by column so that no temporary is formed
    B_.col(j) += (y_[j] * inv_sy) * y_ - (Bs_[j] * inv_sBs) * Bs_;
  // Cancellation can still cost definiteness after many updates: a non-positive diagonal restarts.
  if (!(B_.diagonal().minCoeff() > 0.0) || !B_.allFinite()) reset_hessian();
}

bool SqpSolver::second_order_correction(SmoothProblem&, const Eigen::Ref<const Eigen::VectorXd>& lower,
                                        const Eigen::Ref<const Eigen::VectorXd>& upper,
                                        const Eigen::Ref<const Eigen::VectorXd>& x) {
  // min 0.5 |d_soc|^2  s.t.  J(x) d_soc = -c(x + d), H(x) d_soc >= -h(x + d), x + d + d_soc within the bounds.
  soc_bounds_lower_ = lower - x_trial_;
  soc_bounds_upper_ = upper - x_trial_;
  neg_c_ = -c_trial_;
  soc_zero_.setZero();
  row_lower_ = -h_trial_;  // no rows without inequalities (p = 0)
  const QpInfo qp = soc_qp_.solve(identity_, soc_zero_, jac_, neg_c_, hjac_, row_lower_, row_upper_, soc_bounds_lower_,
                                  soc_bounds_upper_, soc_step_);
  if (qp.status != QpStatus::Solved) return false;
  (void)x;
  x_trial_ += soc_step_;
  return true;
}

SqpResult SqpSolver::solve(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
                           const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> x) noexcept {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const double tol = settings_.tolerance, rho = settings_.elastic_weight;
  SqpResult result;
  c_result_valid_ = false;
  if (p_ > 0 && problem.inequalities() != p_) {
    contiguous_ = 0;
    return result;
  }
  qp_.settings().warm_start = settings_.qp_warm_start;
  predict_start(lower, upper, x);
  x = x.cwiseMax(lower).cwiseMin(upper);
  // f, grad, c, J and (with inequalities) h, H at a point; every value is checked for finiteness by the caller.
  auto evaluate = [&](const Eigen::Ref<const Eigen::VectorXd>& point, Eigen::VectorXd& grad, Eigen::VectorXd& c,
                      Eigen::MatrixXd& jac, Eigen::VectorXd& h, Eigen::MatrixXd& hjac) {
    const double value = problem.evaluate(point, grad, c, jac);
    if (p_ > 0) problem.evaluate_inequalities(point, h, hjac);
    return value;
  };
  auto finite = [&](double value, const Eigen::VectorXd& grad, const Eigen::VectorXd& c, const Eigen::MatrixXd& jac,
                    const Eigen::VectorXd& h, const Eigen::MatrixXd& hjac) {
    return std::isfinite(value) && grad.allFinite() && c.allFinite() && jac.allFinite() &&
           (p_ == 0 || (h.allFinite() && hjac.allFinite()));
  };
  auto ineq_violation = [&](const Eigen::VectorXd& h) { return p_ > 0 ? std::max(0.0, -h.minCoeff()) : 0.0; };
  double f = evaluate(x, grad_, c_, jac_, h_, hjac_);
  result.evaluations = 1;
  if (!finite(f, grad_, c_, jac_, h_, hjac_)) {
    contiguous_ = 0;
    return result;
  }
  penalties_.setZero();
  ineq_penalties_.setZero();
  mu_.setZero();
  best_x_ = x;
  best_c_ = c_;
  double best_violation = c_.lpNorm<Eigen::Infinity>(), best_ineq = ineq_violation(h_), best_f = f;
  auto keep_best = [&](const Eigen::Ref<const Eigen::VectorXd>& point, const Eigen::VectorXd& c_point, double violation,
                       double ineq, double value) {
    // The inequalities are hard (header): the lower violation of h >= 0 first, then feasible beats infeasible;
    // among feasible the lower objective, else the lower violation. Every evaluated point competes, trial points
    // the line search rejected included: when the iterations or the time run out, the command returned is the
    // best point seen, not only the best accepted one.
    if (!std::isfinite(value) || !std::isfinite(violation) || !std::isfinite(ineq)) return;
    const double a_in = std::max(ineq, tol), b_in = std::max(best_ineq, tol);
    const double a_eq = std::max(violation, tol), b_eq = std::max(best_violation, tol);
    const bool better = a_in < b_in || (a_in == b_in && (a_eq < b_eq || (a_eq == b_eq && value < best_f)));
    if (better) best_x_ = point, best_c_ = c_point, best_violation = violation, best_ineq = ineq, best_f = value;
  };
  auto finish = [&](SqpStatus status) {
    if (status != SqpStatus::Converged) x = best_x_;
    result.status = status;
    if (status == SqpStatus::Failed) {
      reset_hessian();  // nothing learnt in a failed solve is trusted by the next one (B, F, the start's history)
    } else {
      c_result_ = status == SqpStatus::Converged ? c_ : best_c_;
      c_result_valid_ = true;  // remember the result for the next call's extrapolated start
      history_[2].swap(history_[1]);
      history_[1].swap(history_[0]);
      history_[0] = x;
      contiguous_ = std::min(contiguous_ + 1, 3);
    }
    result.constraint_violation = status == SqpStatus::Converged ? std::max(c_.lpNorm<Eigen::Infinity>(), ineq_violation(h_))
                                                                 : std::max(best_violation, best_ineq);
    result.objective = status == SqpStatus::Converged ? f : best_f;
    return result;
  };
  // l1 merit f + sum nu_i |c_i| + sum pi_i max(0, -h_i).
  auto merit = [&](double value, const Eigen::VectorXd& c, const Eigen::VectorXd& h) {
    double out = value + penalties_.dot(c.cwiseAbs());
    if (p_ > 0) out += ineq_penalties_.dot((-h).cwiseMax(0.0));
    return out;
  };

  for (int it = 0; it < settings_.max_iterations; ++it) {
    result.iterations = it + 1;
    d_lower_ = lower - x;
    d_upper_ = upper - x;
    neg_c_ = -c_;
    if (!factor_valid_ || updates_since_factor_ >= std::max(8, n_)) {
      if (!refactor()) {
        if (hessian_fresh_) return finish(SqpStatus::Failed);
        reset_hessian();  // B lost definiteness to roundoff: restart the quasi-Newton model
        --it;
        continue;
      }
    }
    H_qp_ = B_;
    H_qp_.diagonal().array() += delta_;
    // QP subproblem (eq 3.37): min 0.5 d'Bd + grad'd  s.t.  J d = -c, H d >= -h, bounds on x + d.
    row_lower_ = -h_;
    QpInfo qp = qp_.solve_with_inverse_factor(F_, H_qp_, grad_, jac_, neg_c_, hjac_, row_lower_, row_upper_, d_lower_, d_upper_, d_);
    result.qp_iterations += qp.iterations;
    bool elastic = false, relaxed = false;  // relaxed: the elastic QP relaxed the inequalities too
    if (qp.status == QpStatus::Solved) {
      lambda_ = qp_.equality_multipliers();
      if (p_ > 0) mu_ = qp_.row_multipliers();
    } else if (qp.status == QpStatus::Infeasible || qp.status == QpStatus::MaxIterations) {
      // Elastic mode: the linearised equalities move into the objective as 0.5 rho |J d + c|^2. The inequalities
      // stay hard rows h + H d >= 0. Where those cannot be met inside the bounds either, they may only not get worse,
      // h + H d >= min(h, 0) (d = 0 meets that and the bounds, so this QP is feasible), and the violated ones are
      // pulled back by 0.5 rho_h (h_i + H_i d)^2 with rho_h = 1e3 rho, ahead of the equalities.
      H_elastic_ = H_qp_;
      H_elastic_.noalias() += rho * jac_.transpose() * jac_;
      g_elastic_ = grad_;
      g_elastic_.noalias() += rho * jac_.transpose() * c_;
      qp = qp_.solve(H_elastic_, g_elastic_, empty_rows_, empty_vec_, hjac_, row_lower_, row_upper_, d_lower_, d_upper_, d_);
      if (p_ > 0 && (qp.status == QpStatus::Infeasible || qp.status == QpStatus::MaxIterations)) {
        result.qp_iterations += qp.iterations;
        relaxed = true;
        const double rho_h = 1e3 * rho;
        for (int i = 0; i < p_; ++i) {
          if (h_[i] >= 0.0) continue;
          H_elastic_.noalias() += rho_h * hjac_.row(i).transpose() * hjac_.row(i);
          g_elastic_.noalias() += (rho_h * h_[i]) * hjac_.row(i).transpose();
        }
        row_lower_ = -h_.cwiseMax(0.0);
        qp = qp_.solve(H_elastic_, g_elastic_, empty_rows_, empty_vec_, hjac_, row_lower_, row_upper_, d_lower_, d_upper_, d_);
      }
      result.qp_iterations += qp.iterations;
      if (qp.status == QpStatus::NonConvex && !hessian_fresh_) {
        // rho J'J swamped a B grown ill-conditioned: restart the quasi-Newton model and try again.
        reset_hessian();
        --it;
        continue;
      }
      if (qp.status != QpStatus::Solved) return finish(SqpStatus::Failed);
      if (p_ > 0 && !result.elastic && !hessian_fresh_) {
        // With inequalities, the first elastic iteration of a call restarts the quasi-Newton model: B learnt on the
        // Lagrangian with O(1) multipliers misjudges the elastic one, whose multipliers are O(rho |c|), and the
        // iterations then crawl along the bounds (examples/obstacle.yaml lost the path, 614 mm, without this restart;
        // docs/methods.md). The equality-only elastic mode keeps B, as it always did.
        reset_hessian();
        result.elastic = true;
        --it;
        continue;
      }
      elastic = true;
      jd_.noalias() = jac_ * d_;
      lambda_ = -rho * (jd_ + c_);
      if (p_ > 0) {  // g + B d = J' lambda + H' mu + lambda_b, the pull's gradient counted in mu
        mu_ = qp_.row_multipliers();
        hd_.noalias() = hjac_ * d_;
        if (relaxed)
          for (int i = 0; i < p_; ++i)
            if (h_[i] < 0.0) mu_[i] -= 1e3 * rho * (h_[i] + hd_[i]);
      }
    } else if (qp.status == QpStatus::NonConvex && !hessian_fresh_) {
      reset_hessian();  // B lost definiteness to roundoff: restart the quasi-Newton model
      --it;
      continue;
    } else {
      return finish(SqpStatus::Failed);
    }
    result.elastic = result.elastic || elastic;
    lambda_bounds_ = qp_.bound_multipliers();
    Bs_.noalias() = B_ * d_;  // = -(grad f - J' lambda - H' mu - lambda_b) at the QP solution
    result.stationarity = Bs_.lpNorm<Eigen::Infinity>();
    const double violation = std::max(c_.lpNorm<Eigen::Infinity>(), ineq_violation(h_));
    if (d_.lpNorm<Eigen::Infinity>() <= tol && violation <= tol) return finish(SqpStatus::Converged);

    // Penalty update of eqs 3.68-3.69: nu_i = max(|lambda_i|, (nu_i + |lambda_i|) / 2), and likewise pi_i from mu_i.
    for (int i = 0; i < m_; ++i)
      penalties_[i] = std::max(std::abs(lambda_[i]), 0.5 * (penalties_[i] + std::abs(lambda_[i])));
    for (int i = 0; i < p_; ++i)
      ineq_penalties_[i] = std::max(std::abs(mu_[i]), 0.5 * (ineq_penalties_[i] + std::abs(mu_[i])));
    const double merit0 = merit(f, c_, h_);
    // Directional derivative of the merit along d: the linearised violations after the step minus today's.
    double slope = grad_.dot(d_);
    if (elastic) slope += penalties_.dot((jd_ + c_).cwiseAbs() - c_.cwiseAbs());
    else slope -= penalties_.dot(c_.cwiseAbs());
    if (p_ > 0) {
      if (elastic) slope += ineq_penalties_.dot((-(h_ + hd_)).cwiseMax(0.0) - (-h_).cwiseMax(0.0));
      else slope -= ineq_penalties_.dot((-h_).cwiseMax(0.0));
    }

    // Backtracking on the l1 merit, with a safeguarded quadratic interpolation. The test allows the
    // merit's own rounding (a few eps |merit|), which near the solution is all that changes.
    const double roundoff = 16.0 * std::numeric_limits<double>::epsilon() * (1.0 + std::abs(merit0));
    auto acceptable = [&](double merit1, double step_length) {
      return std::isfinite(merit1) && merit1 <= merit0 + 1e-4 * step_length * std::min(slope, 0.0) + roundoff;
    };
    double step = 1.0, f_trial = f;
    bool corrected = false;  // d replaced by the corrected step
    for (int ls = 0; ls < 30; ++ls) {
      x_trial_ = x + step * d_;
      f_trial = evaluate(x_trial_, grad_trial_, c_trial_, jac_trial_, h_trial_, hjac_trial_);
      ++result.evaluations;
      keep_best(x_trial_, c_trial_, c_trial_.lpNorm<Eigen::Infinity>(), ineq_violation(h_trial_), f_trial);
      const double merit1 = merit(f_trial, c_trial_, h_trial_);
      if (acceptable(merit1, step)) break;
      if (ls == 0 && !elastic && (m_ > 0 || p_ > 0) && std::isfinite(merit1) && (p_ == 0 || h_trial_.allFinite()) &&
          second_order_correction(problem, lower, upper, x)) {
        // The full step cured the linearised violation but not the true one (Maratos effect): the
        // corrected point x + d + d_soc, with J d_soc = -c(x + d) and H d_soc >= -h(x + d), is tried before shortening.
        f_trial = evaluate(x_trial_, grad_trial_, c_trial_, jac_trial_, h_trial_, hjac_trial_);
        ++result.evaluations;
        ++result.corrections;
        keep_best(x_trial_, c_trial_, c_trial_.lpNorm<Eigen::Infinity>(), ineq_violation(h_trial_), f_trial);
        if (acceptable(merit(f_trial, c_trial_, h_trial_), 1.0)) {
          d_ = x_trial_ - x;
          corrected = true;
          break;
        }
      }
      const double denom = 2.0 * (merit1 - merit0 - slope * step);
      double next = (std::isfinite(merit1) && denom > 0.0) ? -slope * step * step / denom : 0.5 * step;
      step = std::clamp(next, 0.1 * step, 0.5 * step);
    }
    // Every accepted point is checked here (and the start above), so the QP subproblems need not check again.
    if (!finite(f_trial, grad_trial_, c_trial_, jac_trial_, h_trial_, hjac_trial_)) return finish(SqpStatus::Failed);

    // BFGS on the Lagrangian's gradient change (same multipliers on both sides).
    grad_lag_ = grad_;
    grad_lag_.noalias() -= jac_.transpose() * lambda_;
    grad_lag_trial_ = grad_trial_;
    grad_lag_trial_.noalias() -= jac_trial_.transpose() * lambda_;
    if (p_ > 0) {
      grad_lag_.noalias() -= hjac_.transpose() * mu_;
      grad_lag_trial_.noalias() -= hjac_trial_.transpose() * mu_;
    }
    d_ *= step;
    grad_lag_trial_ -= grad_lag_;
    // B d is known from the stationarity measure unless the correction replaced d: B (step d) = step (B d).
    if (!corrected) Bs_ *= step;
    bfgs_update(d_, grad_lag_trial_, !corrected);

    x = x_trial_;
    f = f_trial;
    grad_.swap(grad_trial_);
    c_.swap(c_trial_);
    jac_.swap(jac_trial_);
    if (p_ > 0) {
      h_.swap(h_trial_);
      hjac_.swap(hjac_trial_);
    }
    const double new_violation = std::max(c_.lpNorm<Eigen::Infinity>(), ineq_violation(h_));
    if (d_.lpNorm<Eigen::Infinity>() <= tol) {
      if (new_violation <= tol) return finish(SqpStatus::Converged);
      if (elastic) return finish(SqpStatus::Infeasible);  // stationary for the violation: cannot do better
    }
    if (settings_.time_budget_us > 0.0) {
      const double elapsed_us = std::chrono::duration<double, std::micro>(clock::now() - start).count();
      if (elapsed_us >= settings_.time_budget_us) return finish(SqpStatus::TimeLimit);
    }
  }
  return finish(result.elastic ? SqpStatus::Infeasible : SqpStatus::MaxIterations);
}

}  // namespace holotrack::solvers
