#pragma once
// holotrack's own SQP for small dense problems (thesis 3.3.1 d and 3.3.3): QP subproblems on DenseQp,
// a damped-BFGS Hessian of the Lagrangian (kept between calls: the control loop's problems change
// little from one period to the next), the l1 merit function with the multiplier-driven penalty
// update of eqs 3.68-3.69 and a backtracking line search, an elastic (least-squares) mode when the
// linearised equalities cannot be met inside the bounds, bounded iterations and a wall-clock budget.
//
// Inequalities h(x) >= 0 (SmoothProblem::inequalities, p rows fixed at construction) are linearised as rows
// h + H d >= 0 of the QP subproblem, enter the Lagrangian (grad f = J' lambda + H' mu + lambda_b, mu >= 0), the l1
// merit (penalty pi_i max(0, -h_i), pi from mu as for eqs 3.68-3.69) and the second-order correction. They are hard,
// like the bounds: the elastic mode relaxes the equalities only and keeps every linearised inequality from getting
// worse (h + H d >= min(h, 0)), pulling the violated ones back by 0.5 rho (h_i + H_i d)^2; the best point ranks the
// inequality violation before the equality violation. So a problem whose equalities cannot be met returns the point
// that meets them as closely as h >= 0 allows (Infeasible), and one whose inequalities cannot be met the point that
// violates them least (Infeasible).
#include <Eigen/Core>

#include "holotrack/solvers/dense_qp.hpp"
#include "holotrack/solvers/smooth_problem.hpp"

namespace holotrack::solvers {

enum class SqpStatus {
  Converged,      // |c| <= tolerance, h >= -tolerance and the step (KKT) below tolerance
  Infeasible,     // the equalities (or inequalities) could not be met: x minimises their violation (elastic mode)
  // x is the best point evaluated: the lower inequality violation max(0, -h) first (all within tolerance tie), then
  // feasible (|c| <= tolerance) first, then the lower objective, else the lower |c|
  MaxIterations,
  TimeLimit,      // likewise, budget exhausted
  Failed,         // a QP subproblem failed (non-convex or invalid data): x is the start point
};
const char* to_string(SqpStatus status) noexcept;

struct SqpSolverSettings {
  double tolerance = 1e-10;       // on |c|_inf and on the step |dx|_inf
  int max_iterations = 100;
  double time_budget_us = 0.0;    // 0: none
  double elastic_weight = 1e6;    // rho of the elastic QP, 0.5 rho |J d + c|^2
  double initial_hessian = 1.0;   // B_0 = initial_hessian * I on the first call (and after reset)
  // When a call starts where the previous one ended (x on entry equals its result to 1e-8 relative, as in a
  // control loop warm-started from the last command), start instead from the quadratic extrapolation
  // 3 x_1 - 3 x_2 + x_3 of the last results (linear after two contiguous calls), clipped into the bounds.
  bool extrapolate_start = true;
  bool qp_warm_start = true;      // DenseQpSettings::warm_start of the QP subproblems (previous active set)
};

struct SqpResult {
  SqpStatus status = SqpStatus::Failed;
  int iterations = 0;
  int qp_iterations = 0;
  int evaluations = 0;                // of the problem (each with derivatives)
  int corrections = 0;                // second-order corrections tried
  double objective = 0.0;
  double constraint_violation = 0.0;  // max(|c(x)|_inf, max_i -h_i(x), 0)
  double stationarity = 0.0;          // |grad f - J' lambda - H' mu - lambda_bounds|_inf at the last QP
  bool elastic = false;
};

class SqpSolver {
 public:
  // inequalities: p, the rows of h the problems will have (0: the problems' inequalities are ignored).
  SqpSolver(int variables, int equalities, SqpSolverSettings settings = {}, int inequalities = 0);

  // x holds the start on entry (clipped into the bounds) and the result on exit. No allocation.
  // Failed without iterating when the solver takes inequalities and problem.inequalities() differs from their count.
  SqpResult solve(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
                  const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> x) noexcept;

  // Forgets the quasi-Newton model and the start history (a new run).
  void reset_hessian() noexcept;
  SqpSolverSettings& settings() noexcept { return settings_; }
  // Multipliers of the last QP subproblem (DenseQp's sign convention): grad f = J' lambda + H' mu + lambda_b,
  // mu >= 0 on an active inequality.
  const Eigen::VectorXd& multipliers() const { return lambda_; }
  const Eigen::VectorXd& inequality_multipliers() const { return mu_; }
  const Eigen::VectorXd& bound_multipliers() const { return lambda_bounds_; }
  const Eigen::MatrixXd& hessian() const { return B_; }
  // c(x) at the x returned by the last solve, as the problem evaluated it (any status but Failed): a caller that
  // needs the equality residuals of the result can read them here instead of evaluating the problem again.
  const Eigen::VectorXd& constraint_values() const { return c_result_; }
  bool constraint_values_valid() const { return c_result_valid_; }

 private:
  bool second_order_correction(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
                               const Eigen::Ref<const Eigen::VectorXd>& upper, const Eigen::Ref<const Eigen::VectorXd>& x);
  // Bs_ready: Bs_ already holds B * step (saves a product).
  void bfgs_update(const Eigen::VectorXd& step, const Eigen::VectorXd& grad_lagrangian_change, bool Bs_ready = false);

  bool refactor() noexcept;  // F_ from a Cholesky factorisation of B + delta I; false when not positive definite
  void predict_start(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper,
                     Eigen::Ref<Eigen::VectorXd> x);

  int n_, m_, p_;
  SqpSolverSettings settings_;
  DenseQp qp_, soc_qp_;  // the correction has its own QP, so neither disturbs the other's active-set warm start
  Eigen::MatrixXd B_, H_qp_, H_elastic_, jac_, jac_trial_, empty_rows_;
  Eigen::VectorXd grad_, grad_trial_, c_, c_trial_, x_trial_, d_, d_lower_, d_upper_, g_elastic_, neg_c_;
  Eigen::VectorXd lambda_, lambda_bounds_, best_x_, jd_, grad_lag_, grad_lag_trial_, y_, Bs_, empty_vec_;
  Eigen::VectorXd best_c_, c_result_;  // c at best_x_; c at the returned x
  bool c_result_valid_ = false;
  Eigen::VectorXd penalties_;   // nu_i of the l1 merit f + sum nu_i |c_i|
  // Inequalities: h and its Jacobian at x and at the trial point, the QP rows' lower sides, +inf upper sides,
  // mu, the merit's penalties pi_i and H d.
  Eigen::VectorXd h_, h_trial_, row_lower_, row_upper_, mu_, ineq_penalties_, hd_;
  Eigen::MatrixXd hjac_, hjac_trial_;
  bool hessian_fresh_ = true;   // B is still B_0: scale it on the first update
  Eigen::MatrixXd identity_;
  Eigen::VectorXd soc_zero_, soc_step_, soc_bounds_lower_, soc_bounds_upper_;
  // F with F' (B + delta I) F = I, the QP's inverse factor: refactorised every max(8, n) BFGS updates and kept
  // in between by the product-form update of the BFGS formula (O(n^2) instead of the QP's O(n^3) factorisation).
  Eigen::MatrixXd F_, llt_work_;
  Eigen::VectorXd Fy_, FBs_, w_;
  double delta_ = 0.0;
  bool factor_valid_ = false;
  int updates_since_factor_ = 0;
  Eigen::VectorXd history_[3];  // results of the last calls, newest first
  int contiguous_ = 0;          // how many of them form an unbroken chain of calls (0..3)
};

}  // namespace holotrack::solvers
