// holotrack's SQP (sqp.hpp): the iteration, the merit and its line search, the stopping test and the best point.
// The QP subproblems are in sqp_subproblem.cpp, the quasi-Newton model in sqp_hessian.cpp.
#include "holotrack/solvers/sqp.hpp"

#include <algorithm>
#include <chrono>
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

SqpSolver::SqpSolver(int variables, int equalities, SqpSolverSettings settings, int inequalities, int rows,
                     const StageStructure& stages)
    : n_(variables),
      m_(equalities),
      p_(std::max(inequalities, 0)),
      r_(std::max(rows, 0)),
      settings_(settings),
      qp_(variables, equalities, r_ + p_),
      elastic_qp_(variables, 0, r_ + p_),
      soc_qp_(variables, equalities, r_ + p_),
      B_(Eigen::MatrixXd::Identity(n_, n_) * settings.initial_hessian),
      B0_(B_),
      H_elastic_(n_, n_),
      jac_(m_, n_),
      jac_trial_(m_, n_),
      hjac_(Eigen::MatrixXd::Zero(p_, n_)),
      hjac_trial_(Eigen::MatrixXd::Zero(p_, n_)),
      qp_rows_(Eigen::MatrixXd::Zero(p_ > 0 ? r_ + p_ : 0, n_)),
      empty_rows_(0, n_),
      identity_(Eigen::MatrixXd::Identity(n_, n_)),
      factor_(std::max(n_, 1)),
      stagewise_(stages.stages > 1 && stages.stages * stages.block == variables &&
                         stages.stages * stages.equalities == equalities && stages.stages * stages.inequalities == p_
                     ? StagewiseHessian(stages)
                     : StagewiseHessian()),
      Q_(Eigen::MatrixXd::Zero(n_, n_)),
      G_(Eigen::MatrixXd::Zero(stagewise_.active() ? stages.block : 0, stagewise_.active() ? stages.stages : 0)),
      G_trial_(G_),
      x_(n_),
      x_trial_(n_),
      d_(Eigen::VectorXd::Zero(n_)),
      grad_(n_),
      grad_trial_(n_),
      c_(m_),
      c_trial_(m_),
      h_(Eigen::VectorXd::Zero(p_)),
      h_trial_(Eigen::VectorXd::Zero(p_)),
      g_elastic_(n_),
      neg_c_(m_),
      jd_(m_),
      hd_(p_),
      bounds_lower_(n_),
      bounds_upper_(n_),
      d_lower_(n_),
      d_upper_(n_),
      d_row_lower_(r_ + p_),
      d_row_upper_(r_ + p_),
      row_x_(r_),
      row_work_(r_),
      empty_vec_(0),
      lambda_(Eigen::VectorXd::Zero(m_)),
      mu_(Eigen::VectorXd::Zero(p_)),
      sigma_(Eigen::VectorXd::Zero(r_)),
      lambda_bounds_(Eigen::VectorXd::Zero(n_)),
      penalties_(Eigen::VectorXd::Zero(m_)),
      row_penalties_(Eigen::VectorXd::Zero(r_)),
      ineq_penalties_(Eigen::VectorXd::Zero(p_)),
      s_(n_),
      y_(n_),
      Bs_(n_),
      soc_zero_(Eigen::VectorXd::Zero(n_)),
      soc_step_(n_),
      best_x_(n_),
      best_c_(Eigen::VectorXd::Zero(m_)),
      c_result_(Eigen::VectorXd::Zero(m_)) {
  // The main QPs see only data this solver has checked (finite evaluations, B and F finite): skip their O(n^2)
  // finiteness scan. The correction's QP keeps it (its data is a trial point's).
  for (DenseQp* qp : {&qp_, &elastic_qp_}) {
    qp->settings().check_finite = false;
    qp->settings().compute_residuals = false;  // the iteration reads only the status, the step and the multipliers
  }
  soc_qp_.settings().compute_residuals = false;
}

double SqpSolver::evaluate(SmoothProblem& problem, const Eigen::VectorXd& x, Eigen::VectorXd& grad, Eigen::VectorXd& c,
                           Eigen::MatrixXd& jac, Eigen::VectorXd& h, Eigen::MatrixXd& hjac,
                           Eigen::MatrixXd& stage_grad) {
  ++result_.evaluations;
  const double f = problem.evaluate_all(x, grad, c, jac, h, hjac);
  if (stagewise()) problem.stage_objective_gradients(stage_grad);
  return f;
}

bool SqpSolver::finite(double f, const Eigen::VectorXd& grad, const Eigen::VectorXd& c, const Eigen::MatrixXd& jac,
                       const Eigen::VectorXd& h, const Eigen::MatrixXd& hjac) const {
  return std::isfinite(f) && grad.allFinite() && c.allFinite() && jac.allFinite() && h.allFinite() && hjac.allFinite();
}

double SqpSolver::inequality_violation(const Eigen::VectorXd& h) const {
  return p_ > 0 ? std::max(0.0, -h.minCoeff()) : 0.0;
}

// sum sigma_i viol_i over the rows the merit counts, at R x = row_x.
double SqpSolver::row_violation(const Eigen::VectorXd& row_x) const {
  double v = 0.0;
  const Eigen::VectorXd &lo = *rows_.lower, &hi = *rows_.upper;
  for (int i = merit_rows_from_; i < r_; ++i)
    v += row_penalties_[i] * std::max(0.0, std::max(lo[i] - row_x[i], row_x[i] - hi[i]));
  return v;
}

// Eqs 3.68-3.69 for every row: nu_i = max(|lambda_i|, (nu_i + |lambda_i|) / 2), and likewise sigma for the linear
// rows and pi for the inequalities.
void SqpSolver::penalty_update() {
  const auto update = [](Eigen::VectorXd& penalty, const Eigen::VectorXd& multiplier) {
    for (Eigen::Index i = 0; i < penalty.size(); ++i)
      penalty[i] = std::max(std::abs(multiplier[i]), 0.5 * (penalty[i] + std::abs(multiplier[i])));
  };
  if (!elastic_) update(penalties_, lambda_);
  update(row_penalties_, sigma_);
  update(ineq_penalties_, mu_);
}

// f + sum nu_i |c_i| (elastic: f + rho/2 |c|^2) + sum sigma_i viol_i(R x) + sum pi_i max(0, -h_i).
double SqpSolver::merit(double f, const Eigen::VectorXd& c, const Eigen::VectorXd& h, const Eigen::VectorXd& x) {
  double out = f + (elastic_ ? 0.5 * settings_.elastic_weight * c.squaredNorm() : penalties_.dot(c.cwiseAbs()));
  if (r_ > 0) {
    row_work_.noalias() = *rows_.matrix * x;
    out += row_violation(row_work_);
  }
  if (p_ > 0) out += ineq_penalties_.dot((-h).cwiseMax(0.0));
  return out;
}

void SqpSolver::keep_best(const Eigen::VectorXd& x, const Eigen::VectorXd& c, double f, const Eigen::VectorXd& h) {
  const double violation = c.size() > 0 ? c.lpNorm<Eigen::Infinity>() : 0.0, ineq = inequality_violation(h);
  if (!std::isfinite(f) || !std::isfinite(violation) || !std::isfinite(ineq)) return;
  const double tol = settings_.tolerance;
  const double a_in = std::max(ineq, tol), b_in = std::max(best_ineq_, tol);
  const double a_eq = std::max(violation, tol), b_eq = std::max(best_violation_, tol);
  if (a_in < b_in || (a_in == b_in && (a_eq < b_eq || (a_eq == b_eq && f < best_f_)))) {
    best_x_ = x;
    best_c_ = c;
    best_violation_ = violation;
    best_ineq_ = ineq;
    best_f_ = f;
  }
}

// Sizes checked, x clipped into the bounds and evaluated, penalties and the best point reset. false: the problem's
// sizes differ from the solver's (nothing evaluated).
bool SqpSolver::begin(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
                      const Eigen::Ref<const Eigen::VectorXd>& upper, const Eigen::Ref<const Eigen::VectorXd>& x,
                      double& f) {
  result_ = SqpResult{};
  c_result_valid_ = false;
  rows_ = problem.linear_rows();
  if (problem.variables() != n_ || problem.equalities() != m_ || problem.inequalities() != p_ || rows_.count() != r_ ||
      x.size() != n_ || lower.size() != n_ || upper.size() != n_ ||
      (stagewise_.active() && !(problem.stage_structure() == stagewise_.structure())))
    return false;
  bounds_lower_ = lower;
  bounds_upper_ = upper;
  if (p_ > 0 && r_ > 0) qp_rows_.topRows(r_) = *rows_.matrix;
  qp_.settings().warm_start = elastic_qp_.settings().warm_start = settings_.qp_warm_start;
  x_ = x.cwiseMax(lower).cwiseMin(upper);
  if (stagewise()) {  // B from the stage models (the dense update carries it through the solve)
    stagewise_.assemble(Q_, B_);
    factor_current_ = false;
  }
  f = evaluate(problem, x_, grad_, c_, jac_, h_, hjac_, G_);
  penalties_.setZero();
  row_penalties_.setZero();
  ineq_penalties_.setZero();
  elastic_ = relaxed_ = elastic_restarted_ = retried_ = false;
  best_x_ = x_;
  best_c_ = c_;
  best_violation_ = m_ > 0 ? c_.lpNorm<Eigen::Infinity>() : 0.0;
  best_ineq_ = inequality_violation(h_);
  best_f_ = f;
  return true;
}

// Directional derivative of the merit along d_ (at most 0): the linearised violations after the step minus
// today's.
double SqpSolver::merit_slope() {
  double slope = grad_.dot(d_);
  if (m_ > 0) {
    if (elastic_)
      slope += settings_.elastic_weight * c_.dot(jd_);
    else
      slope -= penalties_.dot(c_.cwiseAbs());
  }
  if (r_ > 0) slope -= row_violation(row_x_);  // R (x + d) meets the merit's rows
  if (p_ > 0) {
    hd_.noalias() = hjac_ * d_;
    slope += ineq_penalties_.dot((-(h_ + hd_)).cwiseMax(0.0) - (-h_).cwiseMax(0.0));
  }
  return std::min(slope, 0.0);
}

// Backtracking on the merit from x_ along d_ with a safeguarded quadratic interpolation and, after a rejected full
// step, one second-order correction. The test allows the merit's own rounding (a few eps |merit|), which near the
// solution is all that changes. The trial point is left in x_trial_ and its evaluation in the *_trial_ members.
SqpSolver::LineSearch SqpSolver::line_search(SmoothProblem& problem, double merit0, double slope, double step,
                                             double violation) {
  const double tol = settings_.tolerance;
  const double roundoff = 16.0 * std::numeric_limits<double>::epsilon() * (1.0 + std::abs(merit0));
  const auto acceptable = [&](double merit1, double length) {
    return std::isfinite(merit1) && merit1 <= merit0 + 1e-4 * length * slope + roundoff;
  };
  LineSearch out;
  for (int ls = 0; ls < 30; ++ls) {
    x_trial_ = x_ + out.length * d_;
    out.f = evaluate(problem, x_trial_, grad_trial_, c_trial_, jac_trial_, h_trial_, hjac_trial_, G_trial_);
    keep_best(x_trial_, c_trial_, out.f, h_trial_);
    const double merit1 = merit(out.f, c_trial_, h_trial_, x_trial_);
    if (acceptable(merit1, out.length)) {
      out.accepted = true;
      return out;
    }
    if (ls == 0) {
      const double trial_violation =
          std::max(m_ > 0 ? c_trial_.lpNorm<Eigen::Infinity>() : 0.0, inequality_violation(h_trial_));
      // Near the solution the merit's change is at rounding level: a tiny full step that does not raise the
      // violation is taken.
      if (std::isfinite(merit1) && step <= std::max(1e-6, step_ratio * tol) &&
          trial_violation <= std::max(violation, tol)) {
        out.accepted = true;
        return out;
      }
      if (!elastic_ && (m_ > 0 || p_ > 0) && std::isfinite(merit1) && h_trial_.allFinite() &&
          second_order_correction()) {
        out.f = evaluate(problem, x_trial_, grad_trial_, c_trial_, jac_trial_, h_trial_, hjac_trial_, G_trial_);
        ++result_.corrections;
        keep_best(x_trial_, c_trial_, out.f, h_trial_);
        if (acceptable(merit(out.f, c_trial_, h_trial_, x_trial_), 1.0)) {
          out.accepted = out.corrected = true;
          return out;
        }
      }
    }
    const double denom = 2.0 * (merit1 - merit0 - slope * out.length);
    const double next =
        (std::isfinite(merit1) && denom > 0.0) ? -slope * out.length * out.length / denom : 0.5 * out.length;
    out.length = std::clamp(next, 0.1 * out.length, 0.5 * out.length);
  }
  return out;
}

// BFGS on the Lagrangian's gradient change from x_ to the accepted x_trial_. In the elastic mode only with
// inequalities (whose elastic multipliers carry the curvature that B + rho J'J lacks where an obstacle blocks the
// path) or where d nearly meets the linearised equalities (|J d + c|_inf <= elastic_update_ratio tolerance): farther
// off, lambda = -rho (J d + c) measures rho rather than the program, and amplifies the roundoff of Jacobian columns
// that are zero in exact arithmetic into B (docs/methods.md, "The SQP"). Returns whether x_trial_ is a KKT point.
bool SqpSolver::update_hessian(const LineSearch& search) {
  const double tol = settings_.tolerance;
  if (elastic_ && p_ == 0 && m_ > 0 &&
      lambda_.lpNorm<Eigen::Infinity>() > settings_.elastic_weight * elastic_update_ratio * tol)
    return false;
  s_ = x_trial_ - x_;
  lagrangian_change();
  if (search.corrected)
    Bs_.noalias() = B_ * s_;
  else
    Bs_ *= search.length;
  // KKT at x + d after a full QP step: y - B s is the Lagrangian's gradient there with the QP's multipliers, the
  // rows and bounds hold with the QP's active set. Small, with c and h met: a first-order point.
  const bool kkt_point = !elastic_ && !search.corrected && search.length == 1.0 && merit_rows_from_ == 0 &&
                         (m_ == 0 || c_trial_.lpNorm<Eigen::Infinity>() <= tol) &&
                         inequality_violation(h_trial_) <= tol &&
                         (y_ - Bs_).lpNorm<Eigen::Infinity>() <= dual_ratio * tol;
  bfgs_update();
  return kkt_point;
}

// The accepted trial point becomes the iterate.
void SqpSolver::take_trial() noexcept {
  x_.swap(x_trial_);
  grad_.swap(grad_trial_);
  c_.swap(c_trial_);
  jac_.swap(jac_trial_);
  h_.swap(h_trial_);
  hjac_.swap(hjac_trial_);
  G_.swap(G_trial_);
}

SqpResult SqpSolver::solve(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
                           const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> x) noexcept {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const double tol = settings_.tolerance;
  double f = 0.0;
  if (!begin(problem, lower, upper, x, f)) return result_;
  if (!finite(f, grad_, c_, jac_, h_, hjac_)) return finish(SqpStatus::Failed, f, x);

  for (int it = 1; it <= settings_.max_iterations; ++it) {
    result_.iterations = it;
    if (!qp_step()) return finish(SqpStatus::Failed, f, x);
    Bs_.noalias() = B_ * d_;  // = -(grad f - J' lambda - A' mu - lambda_b) at the QP solution
    result_.stationarity = Bs_.lpNorm<Eigen::Infinity>();
    const double step = d_.lpNorm<Eigen::Infinity>();
    result_.last_step = step;
    const double violation = std::max(m_ > 0 ? c_.lpNorm<Eigen::Infinity>() : 0.0, inequality_violation(h_));
    // A null step: KKT, or stationary for the violation.
    if (step <= step_ratio * tol && (violation <= tol || elastic_))
      return finish(violation <= tol ? SqpStatus::Converged : SqpStatus::Infeasible, f, x);

    penalty_update();
    const double merit0 = merit(f, c_, h_, x_);
    const LineSearch search = line_search(problem, merit0, merit_slope(), step, violation);
    if (!search.accepted) break;  // no decrease along d: the best point so far
    // Every accepted point is checked here (and the start above), so the QP subproblems need not check again.
    if (!finite(search.f, grad_trial_, c_trial_, jac_trial_, h_trial_, hjac_trial_))
      return finish(SqpStatus::Failed, f, x);
    const bool kkt_point = update_hessian(search);
    take_trial();
    f = search.f;
    if (kkt_point) return finish(SqpStatus::Converged, f, x);
    if (settings_.time_budget_us > 0.0 &&
        std::chrono::duration<double, std::micro>(clock::now() - start).count() >= settings_.time_budget_us)
      return finish(SqpStatus::TimeLimit, f, x);
  }
  return finish(SqpStatus::MaxIterations, f, x);
}

SqpResult SqpSolver::finish(SqpStatus status, double f, Eigen::Ref<Eigen::VectorXd> x) {
  if (status == SqpStatus::Failed) {
    reset_hessian();  // nothing learnt in a failed solve is trusted by the next one
    result_.status = status;
    return result_;
  }
  const bool converged = status == SqpStatus::Converged;
  if (!converged && best_x_.allFinite()) {
    x = best_x_;
    c_result_ = best_c_;
    result_.constraint_violation = std::max(best_violation_, best_ineq_);
    result_.objective = best_f_;
  } else {
    x = x_;
    c_result_ = c_;
    result_.constraint_violation = std::max(m_ > 0 ? c_.lpNorm<Eigen::Infinity>() : 0.0, inequality_violation(h_));
    result_.objective = f;
  }
  c_result_valid_ = true;
  // Out of iterations in the elastic mode with the equalities still missed: they could not be met.
  if (status == SqpStatus::MaxIterations && result_.elastic && result_.constraint_violation > settings_.tolerance)
    status = SqpStatus::Infeasible;
  result_.status = status;
  return result_;
}

}  // namespace holotrack::solvers
