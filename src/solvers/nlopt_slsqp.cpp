#include "holotrack/solvers/nlopt_slsqp.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>

namespace holotrack::solvers {

struct NloptSlsqp::Cache {
  Cache(int n, int m, int p) : x(n), grad(n), c(m), h(p), jac(m, n), hjac(p, n) {}
  SmoothProblem* problem = nullptr;
  bool valid = false;
  int evaluations = 0;
  Eigen::VectorXd x, grad, c, h;
  Eigen::MatrixXd jac, hjac;
  double f = 0.0;

  void at(const double* point) {
    const Eigen::Map<const Eigen::VectorXd> p(point, x.size());
    if (valid && p == x) return;
    x = p;
    f = problem->evaluate_all(x, grad, c, jac, h, hjac);
    valid = true;
    ++evaluations;
  }
  // max(|c|_inf, max(0, -h), the rows' violation) at x (after at()).
  double violation() const {
    double v = c.size() > 0 ? c.lpNorm<Eigen::Infinity>() : 0.0;
    if (h.size() > 0) v = std::max(v, -h.minCoeff());
    const LinearRows rows = problem->linear_rows();
    for (int i = 0; i < rows.count(); ++i) {
      const double rx = rows.matrix->row(i).dot(x);
      v = std::max(v, std::max((*rows.lower)[i] - rx, rx - (*rows.upper)[i]));
    }
    return std::max(v, 0.0);
  }
};

namespace {

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* cache = static_cast<NloptSlsqp::Cache*>(data);
  cache->at(x);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = cache->grad;
  return cache->f;
}

void equalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* cache = static_cast<NloptSlsqp::Cache*>(data);
  cache->at(x);
  Eigen::Map<Eigen::VectorXd>(result, m) = cache->c;
  if (grad) Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, m, n) = cache->jac;
}

// NLopt's inequalities are fc(x) <= 0: fc = -h.
void inequalities(unsigned p, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* cache = static_cast<NloptSlsqp::Cache*>(data);
  cache->at(x);
  Eigen::Map<Eigen::VectorXd>(result, p) = -cache->h;
  if (grad)
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, p, n) = -cache->hjac;
}

// The linear rows as 2r inequalities fc <= 0: rows 0..r-1 R x - upper, rows r..2r-1 lower - R x (a free side: -1,
// zero gradient).
void linear_rows(unsigned two_r, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* cache = static_cast<NloptSlsqp::Cache*>(data);
  const LinearRows rows = cache->problem->linear_rows();
  const int r = static_cast<int>(two_r / 2);
  const Eigen::Map<const Eigen::VectorXd> point(x, n);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> g(grad, grad ? two_r : 0,
                                                                                       grad ? n : 0);
  for (int i = 0; i < r; ++i) {
    const double rx = rows.matrix->row(i).dot(point);
    const double up = (*rows.upper)[i], lo = (*rows.lower)[i];
    result[i] = std::isfinite(up) ? rx - up : -1.0;
    result[r + i] = std::isfinite(lo) ? lo - rx : -1.0;
    if (grad) {
      if (std::isfinite(up))
        g.row(i) = rows.matrix->row(i);
      else
        g.row(i).setZero();
      if (std::isfinite(lo))
        g.row(r + i) = -rows.matrix->row(i);
      else
        g.row(r + i).setZero();
    }
  }
}

}  // namespace

NloptSlsqp::NloptSlsqp(int variables, int equalities_count, double tolerance, int max_evaluations, int inequality_count,
                       int row_count)
    : n_(variables),
      m_(equalities_count),
      p_(inequality_count),
      r_(row_count),
      tolerance_(tolerance),
      opt_(nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(variables))),
      cache_(new Cache(variables, equalities_count, inequality_count)),
      c_tolerances_(Eigen::VectorXd::Constant(equalities_count, tolerance)),
      h_tolerances_(Eigen::VectorXd::Constant(inequality_count, tolerance)),
      row_tolerances_(Eigen::VectorXd::Constant(2 * row_count, tolerance)) {
  nlopt_set_min_objective(opt_, objective, cache_);
  if (m_ > 0) nlopt_add_equality_mconstraint(opt_, static_cast<unsigned>(m_), equalities, cache_, c_tolerances_.data());
  if (p_ > 0)
    nlopt_add_inequality_mconstraint(opt_, static_cast<unsigned>(p_), inequalities, cache_, h_tolerances_.data());
  if (r_ > 0)
    nlopt_add_inequality_mconstraint(opt_, static_cast<unsigned>(2 * r_), linear_rows, cache_, row_tolerances_.data());
  nlopt_set_xtol_rel(opt_, tolerance);
  // The objective is flat near the optimum (|f| ~ 0.1, changes ~1e-12): a relative f tolerance would
  // stop SLSQP early (KKT residual ~1e-7 measured), so only the x tolerance stops it.
  nlopt_set_ftol_rel(opt_, 0.0);
  nlopt_set_maxeval(opt_, max_evaluations);
}

void NloptSlsqp::stop_on_objective_change(double ftol_abs) { nlopt_set_ftol_abs(opt_, ftol_abs); }

void NloptSlsqp::set_time_budget_us(double budget_us) {
  nlopt_set_maxtime(opt_, budget_us > 0.0 ? 1e-6 * budget_us : 0.0);
}

NloptSlsqp::~NloptSlsqp() {
  nlopt_destroy(opt_);
  delete cache_;
}

SqpResult NloptSlsqp::solve(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
                            const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> x) noexcept {
  SqpResult result;
  if (problem.variables() != n_ || problem.equalities() != m_ || problem.inequalities() != p_ ||
      problem.linear_rows().count() != r_)
    return result;
  cache_->problem = &problem;
  cache_->valid = false;
  cache_->evaluations = 0;
  nlopt_set_lower_bounds(opt_, lower.data());
  nlopt_set_upper_bounds(opt_, upper.data());
  x = x.cwiseMax(lower).cwiseMin(upper);
  double f = 0.0;
  last_code_ = nlopt_optimize(opt_, x.data(), &f);
  evaluations_ = cache_->evaluations;
  result.iterations = evaluations_;
  cache_->at(x.data());  // re-check the returned point itself
  result.objective = cache_->f;
  result.constraint_violation = cache_->violation();
  // ROUNDOFF_LIMITED at a feasible point is as good an answer as the tolerance allows.
  const bool success = (last_code_ > 0 && last_code_ != NLOPT_MAXEVAL_REACHED && last_code_ != NLOPT_MAXTIME_REACHED) ||
                       last_code_ == NLOPT_ROUNDOFF_LIMITED;
  if (!std::isfinite(result.objective))
    result.status = SqpStatus::Failed;
  else if (last_code_ == NLOPT_MAXEVAL_REACHED)
    result.status = SqpStatus::MaxIterations;
  else if (last_code_ == NLOPT_MAXTIME_REACHED)
    result.status = SqpStatus::TimeLimit;
  else if (success && result.constraint_violation <= tolerance_)
    result.status = SqpStatus::Converged;
  else if (success)
    result.status = SqpStatus::Infeasible;
  else
    result.status = SqpStatus::Failed;
  return result;
}

}  // namespace holotrack::solvers
