#pragma once
// NLopt's SLSQP (Kraft's algorithm, the one the thesis ran through pyOpt) behind the SmoothProblem
// interface, fed with exact gradients. NLopt 2.7 can report success (e.g. FTOL_REACHED) at a point
// that violates the equalities, so the returned point's feasibility is always re-checked.
// NLopt allocates inside nlopt_optimize: this backend is a reference, not for a hard real-time loop.
#include <Eigen/Core>

#include "holotrack/solvers/smooth_problem.hpp"
#include "holotrack/solvers/sqp.hpp"

struct nlopt_opt_s;

namespace holotrack::solvers {

class NloptSlsqp {
 public:
  // inequalities: rows of SmoothProblem::evaluate_inequalities (h >= 0), met to `tolerance` as well; rows: the
  // problem's constant linear rows (SmoothProblem::linear_rows), given to NLopt as inequalities on both sides (a free
  // side as an inactive constant row).
  NloptSlsqp(int variables, int equalities, double tolerance, int max_evaluations, int inequalities = 0, int rows = 0);
  ~NloptSlsqp();
  NloptSlsqp(const NloptSlsqp&) = delete;
  NloptSlsqp& operator=(const NloptSlsqp&) = delete;

  // Converged when NLopt reports success and max(|c|_inf, max(0, -h), row violation) <= tolerance at the returned x;
  // Infeasible when it reports success but the constraints are violated; MaxIterations / Failed otherwise.
  SqpResult solve(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
                  const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> x) noexcept;
  // Stop when an iteration changes f by less than ftol_abs (NLopt's ftol_abs; xtol_rel = tolerance still applies).
  // By default only the x tolerance stops it (the constructor's comment in nlopt_slsqp.cpp says why).
  void stop_on_objective_change(double ftol_abs);
  // Wall-clock budget per solve (NLopt's maxtime; 0: none); reaching it gives SqpStatus::TimeLimit.
  void set_time_budget_us(double budget_us);
  int last_nlopt_code() const { return last_code_; }
  int last_evaluations() const { return evaluations_; }

  struct Cache;  // the last evaluation, shared by NLopt's objective and constraint callbacks

 private:
  int n_, m_, p_, r_;
  double tolerance_;
  nlopt_opt_s* opt_;
  Cache* cache_;
  Eigen::VectorXd c_tolerances_, h_tolerances_, row_tolerances_;
  int last_code_ = 0;
  int evaluations_ = 0;
};

}  // namespace holotrack::solvers
