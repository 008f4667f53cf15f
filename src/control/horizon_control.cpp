#include "holotrack/control/horizon_control.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/error.hpp"

namespace holotrack::control {
namespace {

const task::TrackingProblem& checked(const task::TrackingProblem& problem, const SqpSettings& settings) {
  settings.validate("", "sqp");
  return problem;
}

StepStatus step_status(const HorizonResult& r, double tolerance) {
  using S = HorizonResult::Status;
  switch (r.status) {
    case S::Converged: return StepStatus::Solved;
    case S::Infeasible: return r.constraint_violation <= 1e3 * tolerance ? StepStatus::Inaccurate : StepStatus::Infeasible;
    case S::MaxIterations: return StepStatus::MaxIterations;
    case S::TimeLimit: return StepStatus::TimeLimit;
    case S::Failed: return StepStatus::Fallback;
  }
  return StepStatus::Fallback;
}

}  // namespace

HorizonSqpController::HorizonSqpController(task::TrackingProblem problem, SqpSettings settings)
    : problem_(std::move(problem)),
      settings_(settings),
      nlp_(checked(problem_, settings_), settings_),
      nv_(nlp_.variables()),
      ne_(nlp_.equalities()),
      nr_(nlp_.rows()),
      qp_(nv_, ne_, std::max(nr_ + nlp_.inequalities(), 1)),
      elastic_qp_(nv_, 1, std::max(nr_ + nlp_.inequalities(), 1)),
      B_(Eigen::MatrixXd::Zero(nv_, nv_)),
      s_(Eigen::VectorXd::Zero(nv_)),
      y_(Eigen::VectorXd::Zero(nv_)),
      Bs_(Eigen::VectorXd::Zero(nv_)),
      factor_(nv_),
      jac_(Eigen::MatrixXd::Zero(ne_, nv_)),
      jac_trial_(Eigen::MatrixXd::Zero(ne_, nv_)),
      H_elastic_(Eigen::MatrixXd::Zero(nv_, nv_)),
      x_(Eigen::VectorXd::Zero(nv_)),
      x_trial_(Eigen::VectorXd::Zero(nv_)),
      d_(Eigen::VectorXd::Zero(nv_)),
      grad_(Eigen::VectorXd::Zero(nv_)),
      grad_trial_(Eigen::VectorXd::Zero(nv_)),
      c_(Eigen::VectorXd::Zero(ne_)),
      c_trial_(Eigen::VectorXd::Zero(ne_)),
      g_elastic_(Eigen::VectorXd::Zero(nv_)),
      lambda_elastic_(Eigen::VectorXd::Zero(ne_)),
      neg_c_(Eigen::VectorXd::Zero(ne_)),
      lower_(Eigen::VectorXd::Zero(nv_)),
      upper_(Eigen::VectorXd::Zero(nv_)),
      row_lower_(Eigen::VectorXd::Zero(nr_)),
      row_upper_(Eigen::VectorXd::Zero(nr_)),
      d_lower_(Eigen::VectorXd::Zero(nv_)),
      d_upper_(Eigen::VectorXd::Zero(nv_)),
      d_row_lower_(Eigen::VectorXd::Zero(nr_ + nlp_.inequalities())),
      d_row_upper_(Eigen::VectorXd::Zero(nr_ + nlp_.inequalities())),
      row_x_(Eigen::VectorXd::Zero(nr_)),
      row_d_(Eigen::VectorXd::Zero(nr_)),
      row_trial_(Eigen::VectorXd::Zero(nr_)),
      u_safe_(Eigen::VectorXd::Zero(problem_.dof())),
      last_command_(Eigen::VectorXd::Zero(problem_.dof())),
      empty_rows_(Eigen::MatrixXd::Zero(0, nv_)),
      empty_vec_(Eigen::VectorXd::Zero(0)),
      ni_(nlp_.inequalities()),
      h_(Eigen::VectorXd::Zero(ni_)),
      h_trial_(Eigen::VectorXd::Zero(ni_)),
      best_x_(Eigen::VectorXd::Zero(ni_ > 0 ? nv_ : 0)),
      h_jac_(Eigen::MatrixXd::Zero(ni_, nv_)),
      h_jac_trial_(Eigen::MatrixXd::Zero(ni_, nv_)),
      qp_rows_(Eigen::MatrixXd::Zero(ni_ > 0 ? nr_ + ni_ : 0, nv_)),
      mu_elastic_(Eigen::VectorXd::Zero(ni_)) {
  if (ni_ > 0) qp_rows_.topRows(nr_) = nlp_.row_matrix();
  solvers::DenseQpSettings& qp = qp_.settings();
  qp.check_finite = false;        // B_ is kept finite (bfgs_update), the rows are constant, qp_step checks the rest
  qp.compute_residuals = false;   // only the solution, status and multipliers are used
  reset_hessian();
}

// B_0 = mu I + the exact Hessian of the quadratic terms (positive definite since mu > 0).
void HorizonSqpController::reset_hessian() noexcept {
  factor_current_ = false;
  B_ = nlp_.quadratic_hessian();
  B_.diagonal().array() += settings_.horizon_metric;
}

// The plan moves one stage on: so does the quasi-Newton model, block (k, j) <- block (k+1, j+1); the last stage
// keeps its diagonal block and loses its coupling.
void HorizonSqpController::shift_hessian() noexcept {
  factor_current_ = false;
  const int n = problem_.dof(), N = nlp_.stages();
  for (int j = 0; j + 1 < N; ++j)
    for (int k = 0; k + 1 < N; ++k) B_.block(k * n, j * n, n, n) = B_.block((k + 1) * n, (j + 1) * n, n, n);
  const int last = (N - 1) * n;
  for (int k = 0; k + 1 < N; ++k) {
    B_.block(last, k * n, n, n).setZero();
    B_.block(k * n, last, n, n).setZero();
  }
}

// Powell's damped BFGS (Nocedal & Wright, Procedure 18.2) with s the step and y the change of the Lagrangian's gradient
// (Bs_ = B s computed by the caller).
void HorizonSqpController::bfgs_update() noexcept {
  const double sBs = s_.dot(Bs_);
  if (!(sBs > 1e-14 * B_.diagonal().maxCoeff() * s_.squaredNorm()) || s_.lpNorm<Eigen::Infinity>() < 1e-13) return;
  double sy = s_.dot(y_);
  if (sy < 0.2 * sBs) {
    const double theta = 0.8 * sBs / (sBs - sy);
    y_ = theta * y_ + (1.0 - theta) * Bs_;
    sy = s_.dot(y_);
  }
  if (!(sy > 1e-300) || !y_.allFinite()) return;
  const double inv_sy = 1.0 / sy, inv_sBs = 1.0 / sBs;
  for (int j = 0; j < nv_; ++j) B_.col(j) += (y_[j] * inv_sy) * y_ - (Bs_[j] * inv_sBs) * Bs_;
  if (!(B_.diagonal().minCoeff() > 0.0) || !B_.allFinite()) {
    reset_hessian();
    return;
  }
  if (factor_current_) factor_current_ = factor_.bfgs_update(s_, y_);  // the same (damped) pair
}

std::string HorizonSqpController::name() const { return "sqp-horizon-" + std::to_string(settings_.horizon); }

void HorizonSqpController::reset() noexcept {
  have_plan_ = false;
  nlp_.reset();
  reset_hessian();
}

bool HorizonSqpController::qp_step() {
  // With distance inequalities the QP's rows are the constant ones, then h + H d >= 0 (inequality_rows).
  const Eigen::MatrixXd& rows = ni_ > 0 ? qp_rows_ : nlp_.row_matrix();
  merit_rows_from_ = 0;
  neg_c_ = -c_;
  d_lower_ = lower_ - x_;
  d_upper_ = upper_ - x_;
  if (nr_ > 0) {
    row_x_.noalias() = nlp_.row_matrix() * x_;
    d_row_lower_.head(nr_) = row_lower_ - row_x_;
    d_row_upper_.head(nr_) = row_upper_ - row_x_;
  }
  if (ni_ > 0) {
    if (!h_.allFinite() || !h_jac_.allFinite()) return false;
    inequality_rows();
  }
  // qp_ does not check for NaN/inf: B_ is kept finite (bfgs_update), the rows are constant; the program's values
  // are checked here (a non-finite one fails the step, as DenseQp's InvalidInput did).
  if (!grad_.allFinite() || !c_.allFinite() || !jac_.allFinite()) return false;
  if (!factor_current_) {
    factor_current_ = factor_.factorise(B_);
    if (!factor_current_) {  // the quasi-Newton model lost its definiteness numerically
      reset_hessian();
      factor_current_ = factor_.factorise(B_);
      if (!factor_current_) return false;
    }
  }
  solvers::QpInfo info =
      qp_.solve_with_inverse_factor(factor_.matrix(), B_, grad_, jac_, neg_c_, rows, d_row_lower_, d_row_upper_, d_lower_, d_upper_, d_);
  result_.qp_iterations += info.iterations;
  if (info.status == solvers::QpStatus::Solved) {
    elastic_ = false;
    return true;
  }
  // Elastic mode: minimise f's model + rho/2 |J d + c|^2 within the bounds and rows.
  H_elastic_ = B_;
  H_elastic_.noalias() += elastic_weight * jac_.transpose() * jac_;
  g_elastic_ = grad_;
  g_elastic_.noalias() += elastic_weight * jac_.transpose() * c_;
  info = elastic_qp_.solve(H_elastic_, g_elastic_, empty_rows_, empty_vec_, rows, d_row_lower_, d_row_upper_, d_lower_, d_upper_,
                           d_);
  result_.qp_iterations += info.iterations;
  if (info.status == solvers::QpStatus::Solved) {
    elastic_ = true;
    return restart_for_elastic() ? qp_step() : true;
  }
  // The distance inequalities cannot be met inside the bounds and rows either: they may only not get worse, the
  // violated ones pulled back (relax_inequality_rows).
  if (ni_ > 0 && relax_inequality_rows()) {
    info = elastic_qp_.solve(H_elastic_, g_elastic_, empty_rows_, empty_vec_, rows, d_row_lower_, d_row_upper_, d_lower_,
                             d_upper_, d_);
    result_.qp_iterations += info.iterations;
    if (info.status == solvers::QpStatus::Solved) {
      elastic_ = true;
      return restart_for_elastic() ? qp_step() : true;
    }
  }
  // The rows themselves cannot be met: a joint runs towards its limit faster than the trust box between stages
  // lets it brake. The physical limits win: drop the trust rows (k >= 1) and keep the joint-limit rows.
  const int trust = nlp_.trust_rows();
  if (ni_ > 0 && !ineq_relaxed_) relax_inequality_rows();
  d_row_lower_.head(trust).setConstant(-std::numeric_limits<double>::infinity());
  d_row_upper_.head(trust).setConstant(std::numeric_limits<double>::infinity());
  info = elastic_qp_.solve(H_elastic_, g_elastic_, empty_rows_, empty_vec_, rows, d_row_lower_, d_row_upper_, d_lower_, d_upper_,
                           d_);
  result_.qp_iterations += info.iterations;
  if (info.status == solvers::QpStatus::Solved) {
    elastic_ = true;
    result_.trust_relaxed = true;
    merit_rows_from_ = trust;  // the trust rows are not met by d: the merit leaves them out
    return restart_for_elastic() ? qp_step() : true;
  }
  if (ni_ > 0 && !qp_retried_) {  // B grown ill-conditioned under the elastic multipliers (NonConvex): restart it once
    qp_retried_ = true;
    reset_hessian();
    const bool solved = qp_step();
    qp_retried_ = false;
    return solved;
  }
  return false;
}

// |r(x)|_1: by how much the linear rows (from merit_rows_from_ on) are violated at R x = row_x. The bounds are met
// by every iterate (the start is clipped into them, a step stays between two points that meet them); the rows are
// not: the shifted plan may leave them (their sides move with theta and u_prev), and a step shorter than d only
// goes part of the way.
double HorizonSqpController::row_violation(const Eigen::Ref<const Eigen::VectorXd>& row_x) const noexcept {
  double v = 0.0;
  for (int i = merit_rows_from_; i < nr_; ++i) v += std::max(0.0, std::max(row_lower_[i] - row_x[i], row_x[i] - row_upper_[i]));
  return v;
}

void HorizonSqpController::solve(double budget_us, const std::chrono::steady_clock::time_point& start) noexcept {
  using S = HorizonResult::Status;
  const double tol = settings_.tolerance;
  elastic_ = false;
  penalty_ = 0.0;
  row_penalty_ = 0.0;
  double f = evaluate(x_, grad_, c_, jac_, h_, h_jac_);  // with the distance inequalities
  ineq_penalty_ = 0.0;  // distance inequalities: the merit's pi, the elastic restart and the best point
  elastic_restarted_ = false;
  if (ni_ > 0) best_x_ = x_;
  best_ineq_ = inequality_violation(h_);
  result_.status = S::MaxIterations;
  for (int it = 1; it <= settings_.max_iterations; ++it) {
    if (!qp_step()) {
      result_.status = S::Failed;
      break;
    }
    result_.iterations = it;
    const double step = d_.lpNorm<Eigen::Infinity>();
    const double violation = std::max(c_.lpNorm<Eigen::Infinity>(), inequality_violation(h_));  // with h >= 0
    result_.last_step = step;
    if (step <= step_ratio * tol && (violation <= tol || elastic_)) {  // KKT: a null step of a feasible point
      result_.status = violation <= tol ? S::Converged : S::Infeasible;
      break;
    }
    // Merit: l1 exact penalty f + nu |c|_1 (nu above the multipliers, eqs 3.68-3.69 in one scalar), or in elastic
    // mode the elastic objective f + rho/2 |c|^2 itself. D is the directional derivative along d.
    // The violated linear rows are in the merit too, nu |r|_1 (x + d meets them, the merit decreases along d
    // when nu is above their multipliers as well); without them a start outside the rows is left at half steps.
    // R (x + alpha d) = R x + alpha R d (row_x_ holds R x from qp_step).
    double merit0, slope;
    bool elastic_update = false;
    const solvers::DenseQp& qp = elastic_ ? elastic_qp_ : qp_;
    const double row_multiplier = nr_ > 0 ? qp.row_multipliers().head(nr_).lpNorm<Eigen::Infinity>() : 0.0;
    double rows0 = 0.0;
    if (nr_ > 0) {
      row_d_.noalias() = nlp_.row_matrix() * d_;
      rows0 = row_violation(row_x_);
    }
    if (!elastic_) {
      const double lambda_max = std::max(ne_ > 0 ? qp_.equality_multipliers().lpNorm<Eigen::Infinity>() : 0.0,
                                         rows0 > 0.0 ? row_multiplier : 0.0);
      penalty_ = std::max(1.1 * lambda_max, 0.5 * (penalty_ + 1.1 * lambda_max));
      row_penalty_ = penalty_;
      merit0 = f + penalty_ * (c_.lpNorm<1>() + rows0);
      slope = grad_.dot(d_) - penalty_ * (c_.lpNorm<1>() + rows0);
    } else {
      row_penalty_ = std::max(1.1 * row_multiplier, 0.5 * (row_penalty_ + 1.1 * row_multiplier));
      merit0 = f + 0.5 * elastic_weight * c_.squaredNorm() + row_penalty_ * rows0;
      neg_c_.noalias() = jac_ * d_;  // J d (neg_c_ is free here)
      // The elastic QP's B d + g + rho J' (J d + c) = A' mu is the QP's with lambda = -rho (J d + c): the
      // multipliers of the equalities for the BFGS update below, when d nearly meets the linearised equalities
      // (|J d + c|_inf <= 1e3 tolerance, where an elastic end counts Inaccurate, not Infeasible). Farther off, lambda
      // measures rho rather than the program, and B is left as it is.
      lambda_elastic_ = -elastic_weight * (neg_c_ + c_);
      elastic_update = lambda_elastic_.lpNorm<Eigen::Infinity>() <= elastic_weight * 1e3 * tol;
      slope = grad_.dot(d_) + elastic_weight * c_.dot(neg_c_) - row_penalty_ * rows0;
    }
    if (ni_ > 0) add_inequality_merit(merit0, slope);  // + pi sum max(0, -h)
    slope = std::min(slope, 0.0);
    double alpha = 1.0, f_trial = 0.0;
    bool accepted = false;
    for (int ls = 0; ls < 30 && !accepted; ++ls, alpha *= 0.5) {
      x_trial_ = x_ + alpha * d_;
      f_trial = evaluate(x_trial_, grad_trial_, c_trial_, jac_trial_, h_trial_, h_jac_trial_);
      double rows_trial = 0.0;
      if (rows0 > 0.0) {
        row_trial_ = row_x_ + alpha * row_d_;
        rows_trial = row_violation(row_trial_);
      }
      const double merit = (elastic_ ? f_trial + 0.5 * elastic_weight * c_trial_.squaredNorm() + row_penalty_ * rows_trial
                                     : f_trial + penalty_ * (c_trial_.lpNorm<1>() + rows_trial)) +
                           ineq_penalty_ * inequality_violation_sum(h_trial_);
      accepted = std::isfinite(merit) && merit <= merit0 + 1e-4 * alpha * slope + 1e-15 * std::abs(merit0);
      // Near the solution the merit's change is at rounding level: a tiny full step that does not raise the
      // violation is taken.
      if (!accepted && ls == 0 && step <= std::max(1e-6, step_ratio * tol))
        accepted = std::isfinite(merit) &&
                   std::max(c_trial_.lpNorm<Eigen::Infinity>(), inequality_violation(h_trial_)) <= std::max(violation, tol);
      if (accepted) break;
    }
    if (!accepted) break;  // no decrease along d: keep x (MaxIterations)
    bool kkt_point = false;
    // y = grad L(x+) - grad L(x), grad L = grad f - J' lambda with the QP's multipliers (DenseQp's sign convention).
    if (elastic_ && ni_ > 0) {
      elastic_bfgs_update();  // with distance inequalities the elastic iterations update B on the elastic Lagrangian
    } else if (!elastic_ || elastic_update) {
      const Eigen::Ref<const Eigen::VectorXd> lambda = elastic_ ? Eigen::Ref<const Eigen::VectorXd>(lambda_elastic_)
                                                                : qp_.equality_multipliers();
      s_ = x_trial_ - x_;
      y_ = grad_trial_ - grad_;
      y_.noalias() -= jac_trial_.transpose() * lambda;
      y_.noalias() += jac_.transpose() * lambda;
      if (ni_ > 0) inequality_lagrangian_change();  // not elastic here
      Bs_.noalias() = B_ * s_;
      // KKT at x + d after a full step: the QP's solution has B d + g - J' lambda - A' mu - H' mu_h = 0, so y - B s is
      // the gradient of the Lagrangian at x + d with the QP's multipliers (lambda, mu, mu_h); the linear rows and
      // bounds hold there with the QP's active set (complementary, mu of the right signs). Small, with the equalities
      // and the distance inequalities met: a first-order point, with no further QP needed to see that its step is short.
      if (!elastic_ && alpha == 1.0 && merit_rows_from_ == 0 && c_trial_.lpNorm<Eigen::Infinity>() <= tol &&
          inequality_violation(h_trial_) <= tol && (y_ - Bs_).lpNorm<Eigen::Infinity>() <= dual_ratio * tol)
        kkt_point = true;
      bfgs_update();
    }
    x_.swap(x_trial_);
    grad_.swap(grad_trial_);
    c_.swap(c_trial_);
    jac_.swap(jac_trial_);
    if (ni_ > 0) {  // distance inequalities
      h_.swap(h_trial_);
      h_jac_.swap(h_jac_trial_);
      keep_best();
    }
    f = f_trial;
    if (kkt_point) {
      result_.status = S::Converged;
      break;
    }
    if (budget_us > 0.0 &&
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() > budget_us) {
      result_.status = S::TimeLimit;
      break;
    }
  }
  if (ni_ > 0 && result_.status != S::Converged) restore_best(f);  // distance inequalities: the least violation seen
  result_.objective = f;
  result_.constraint_violation = std::max(c_.lpNorm<Eigen::Infinity>(), inequality_violation(h_));
  result_.elastic = elastic_;
  if (result_.status != S::Converged && result_.status != S::Failed && elastic_ && result_.constraint_violation > tol)
    result_.status = S::Infeasible;
}

void HorizonSqpController::step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                                const Eigen::Ref<const Eigen::VectorXd>& u_prev, Command& command) noexcept {
  const auto start = std::chrono::steady_clock::now();
  StepInfo& info = command.info;
  info = StepInfo{};
  const int n = problem_.dof(), N = nlp_.stages();
  result_ = HorizonResult{};
  if (!theta.allFinite() || !std::isfinite(t_s)) {
    command.u.setZero();
    info.status = StepStatus::Fallback;
    have_plan_ = false;
  } else {
    for (int i = 0; i < n; ++i) u_safe_[i] = std::isfinite(u_prev[i]) ? u_prev[i] : 0.0;
    nlp_.set_step(theta, t_s, u_safe_, lower_, upper_, row_lower_, row_upper_);
    // Warm start: the previous plan shifted by one stage (its last stage repeated) when the command applied is the
    // one this controller returned; otherwise u_prev at every stage.
    const bool shifted = have_plan_ && (u_safe_ - last_command_).lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + last_command_.lpNorm<Eigen::Infinity>());
    if (shifted) {
      for (int k = 0; k + 1 < N; ++k) x_.segment(k * n, n) = x_.segment((k + 1) * n, n);
      shift_hessian();
    } else {
      for (int k = 0; k < N; ++k) x_.segment(k * n, n) = u_safe_;
    }
    result_.shifted_start = shifted;
    x_ = x_.cwiseMax(lower_).cwiseMin(upper_);
    solve(settings_.time_budget_us, start);
    if (!x_.allFinite()) {  // cannot happen with finite data; never hand it on
      x_.setZero();
      result_.status = HorizonResult::Status::Failed;
    }
    info.status = step_status(result_, settings_.tolerance);
    info.iterations = result_.iterations;
    command.u = x_.head(n);
    have_plan_ = result_.status != HorizonResult::Status::Failed;
  }
  info.guard_clipped = guard_command(problem_.robot->limits(), theta, problem_.period_s, command.u);
  last_command_ = command.u;
  if (theta.allFinite()) nlp_.first_stage_residuals(command.u, info.tracking_residual_m, info.constraint_residual);
  info.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

std::unique_ptr<Controller> make_horizon_controller(const task::TrackingProblem& problem, const SqpSettings& settings) {
  return std::make_unique<HorizonSqpController>(problem, settings);
}

}  // namespace holotrack::control
