#pragma once
// holotrack's SQP for small dense programs (thesis 3.3.1 d and 3.3.3), the one solver of every SQP block at every
// horizon (control/sqp_control.hpp; docs/methods.md, "The SQP solver", gives the measurements behind each rule):
// - QP subproblems (eq 3.37) on DenseQp with the problem's equalities, its inequalities h(x) >= 0 linearised as rows
//   h + H d >= 0, its constant linear rows (SmoothProblem::linear_rows) and the bounds;
// - a damped-BFGS model B of the Lagrangian's Hessian, started from mu I + the exact Hessian of the problem's
//   quadratic terms, kept between calls (a control loop's programs change little from one period to the next) and
//   shifted by one block when the caller shifts its plan (shift_hessian); the QP takes B through a lower-triangular
//   inverse factor F (F' B F = I) kept by its O(n^2) BFGS update (LowerInverseFactor). A problem with two or more
//   stages (SmoothProblem::stage_structure) also has the stagewise model (StagewiseHessian): every iteration updates
//   each stage's matrix with its own pair, the shift moves the stages, and B is assembled from them at the start of
//   each solve; within a solve the dense update carries B and F on, so no iteration factorises;
// - an elastic mode when the linearised equalities cannot be met within the bounds, rows and inequalities: they
//   move into the QP's objective as 0.5 rho |J d + c|^2. The inequalities stay hard; where even they cannot be met
//   they may only not get worse (h + H d >= min(h, 0)) and the violated ones are pulled back by
//   0.5 rho_h (h_i + H_i d)^2, rho_h = 1e3 rho (inequality_weight_ratio). Where the rows cannot be met either, the
//   droppable ones go;
// - the l1 merit f + sum nu_i |c_i| + sum sigma_i viol_i(R x) + sum pi_i max(0, -h_i) with the per-row penalty
//   update of eqs 3.68-3.69 (in elastic mode f + rho/2 |c|^2 in place of the equality terms, the elastic QP's own
//   objective), a backtracking line search with safeguarded quadratic interpolation and a second-order correction;
// - one stopping test: a QP step |d|_inf <= 1e3 tolerance at a point meeting c and h to the tolerance, or a full
//   step to such a point whose Lagrangian gradient (with the QP's multipliers) is below 50 tolerance;
// - one best-point rule: when the iterations or the time run out, the best point evaluated (trial points
//   included): the lower inequality violation first, then the lower equality violation (both floored at the
//   tolerance), then the lower objective.
#include <Eigen/Core>

#include "holotrack/solvers/dense_qp.hpp"
#include "holotrack/solvers/lower_inverse_factor.hpp"
#include "holotrack/solvers/smooth_problem.hpp"
#include "holotrack/solvers/stagewise_hessian.hpp"

namespace holotrack::solvers {

enum class SqpStatus {
  Converged,      // |c| <= tolerance, h >= -tolerance and the stopping test met
  Infeasible,     // the equalities (or inequalities) could not be met: x minimises their violation (elastic mode)
  MaxIterations,  // x is the best point evaluated (header)
  TimeLimit,      // likewise, budget exhausted
  Failed,         // a QP subproblem failed or an evaluation was not finite: x is the start point
};
const char* to_string(SqpStatus status) noexcept;

struct SqpSolverSettings {
  double tolerance = 1e-10;  // on |c|_inf and max(0, -h); the step and dual tests scale with it (header)
  int max_iterations = 100;
  double time_budget_us = 0.0;  // 0: none
  // rho of the elastic QP, 0.5 rho |J d + c|^2 (c in the problem's units: m and rad for the SQP's programs). Large
  // keeps the equalities nearly met when they cannot be met exactly; larger makes the elastic QP ill-conditioned.
  double elastic_weight = 1e6;
  double initial_hessian = 1.0;  // mu of B_0 = mu I + the problem's constant Hessian
  bool qp_warm_start = true;     // DenseQpSettings::warm_start of the QP subproblems (previous active set)
  // With a stage structure of more than one stage, B is the stagewise model (StagewiseHessian) rather than one dense
  // BFGS matrix (header; false: the dense model, kept for the benchmarks' comparison).
  bool stagewise_hessian = true;
};

struct SqpResult {
  SqpStatus status = SqpStatus::Failed;
  int iterations = 0;
  int qp_iterations = 0;
  int evaluations = 0;  // of the problem (each with derivatives)
  int corrections = 0;  // second-order corrections tried
  double objective = 0.0;
  double constraint_violation = 0.0;  // max(|c(x)|_inf, max_i -h_i(x), 0)
  double stationarity = 0.0;          // |B d|_inf = |grad f - J' lambda - A' mu|_inf at the last QP
  double last_step = 0.0;             // |d|_inf of the last QP step
  bool elastic = false;               // the elastic mode was used
  bool rows_dropped = false;          // the droppable rows were dropped at some iteration
};

class SqpSolver {
 public:
  // The sizes of the problems it will solve: variables, equalities, inequalities h >= 0, constant rows and the stage
  // structure (SmoothProblem::stage_structure).
  SqpSolver(int variables, int equalities, SqpSolverSettings settings = {}, int inequalities = 0, int rows = 0,
            const StageStructure& stages = {});

  // x holds the start on entry (clipped into the bounds) and the result on exit. No allocation, no throw.
  // Failed without iterating when the problem's sizes differ from the solver's.
  SqpResult solve(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
                  const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> x) noexcept;

  // B_0 = mu I + constant (n x n, symmetric positive semidefinite); B is reset to it. Allocates nothing.
  void set_initial_hessian(const Eigen::Ref<const Eigen::MatrixXd>& constant);
  // Forgets the quasi-Newton model.
  void reset_hessian() noexcept;
  // A new run: the quasi-Newton model and the QP subproblems' warm starts forgotten, so that the solves that follow
  // are those of a new solver.
  void reset() noexcept;
  // The caller's plan moved one block of `block` variables on: block (k, j) of B <- block (k+1, j+1); the last
  // block keeps its diagonal and loses its coupling. With the stagewise model its stages move instead.
  void shift_hessian(int block) noexcept;

  SqpSolverSettings& settings() noexcept { return settings_; }
  // Multipliers of the last QP subproblem (DenseQp's sign convention): grad f = J' lambda + R' sigma + H' mu +
  // lambda_b.
  const Eigen::VectorXd& multipliers() const { return lambda_; }
  const Eigen::VectorXd& inequality_multipliers() const { return mu_; }
  const Eigen::VectorXd& bound_multipliers() const { return lambda_bounds_; }
  const Eigen::MatrixXd& hessian() const { return B_; }
  // c(x) at the x returned by the last solve, as the problem evaluated it (any status but Failed).
  const Eigen::VectorXd& constraint_values() const { return c_result_; }
  bool constraint_values_valid() const { return c_result_valid_; }

  // The solver's tuned constants, each a ratio to a setting. Changing one changes every SQP block's numbers.
  // Stopping-test ratios (header): the step test |d|_inf <= step_ratio tolerance (1e-7 rad/s at 1e-10) and the
  // dual test |grad L|_inf <= dual_ratio tolerance after a full step. Larger: fewer iterations, a looser KKT point;
  // smaller: steps at rounding level must still shrink, and the solve ends at the iteration cap instead.
  static constexpr double step_ratio = 1e3;
  static constexpr double dual_ratio = 50.0;
  // rho_h / rho: the weight of a violated inequality's pull in the elastic QP over the equalities' (header). Large
  // puts obstacles ahead of the equalities; much larger would make the elastic QP ill-conditioned.
  static constexpr double inequality_weight_ratio = 1e3;
  // In the elastic mode without inequalities, BFGS updates only while |lambda|_inf <= rho elastic_update_ratio
  // tolerance (|J d + c|_inf within that many tolerances): larger lets lambda = -rho (J d + c), which measures rho
  // rather than the program, into B; smaller leaves B at its last value through more of the elastic steps.
  static constexpr double elastic_update_ratio = 1e3;

 private:
  double evaluate(SmoothProblem& problem, const Eigen::VectorXd& x, Eigen::VectorXd& grad, Eigen::VectorXd& c,
                  Eigen::MatrixXd& jac, Eigen::VectorXd& h, Eigen::MatrixXd& hjac, Eigen::MatrixXd& stage_grad);
  bool stagewise() const { return stagewise_.active() && settings_.stagewise_hessian; }
  bool finite(double f, const Eigen::VectorXd& grad, const Eigen::VectorXd& c, const Eigen::MatrixXd& jac,
              const Eigen::VectorXd& h, const Eigen::MatrixXd& hjac) const;
  double inequality_violation(const Eigen::VectorXd& h) const;  // max(0, -min h)
  double row_violation(const Eigen::VectorXd& row_x) const;     // sum sigma_i viol_i of the merit's rows at R x
  void penalty_update();
  double merit(double f, const Eigen::VectorXd& c, const Eigen::VectorXd& h, const Eigen::VectorXd& x);
  // The named steps of solve(): the start, the merit's slope along d_, the line search, the Hessian update and the
  // move to the accepted point.
  struct LineSearch {
    bool accepted = false, corrected = false;  // corrected: by the second-order correction
    double length = 1.0;                       // alpha
    double f = 0.0;                            // objective at x_trial_
  };
  bool begin(SmoothProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& lower,
             const Eigen::Ref<const Eigen::VectorXd>& upper, const Eigen::Ref<const Eigen::VectorXd>& x, double& f);
  double merit_slope();
  LineSearch line_search(SmoothProblem& problem, double merit0, double slope, double step, double violation);
  bool update_hessian(const LineSearch& search);
  void take_trial() noexcept;
  // The QP subproblem at x_ and its fallbacks (header), d into d_; false when every form failed.
  bool qp_step();
  const Eigen::MatrixXd& qp_rows() const;  // the QP's rows: R, then H(x) with inequalities
  bool solve_elastic();
  bool relax_inequalities();
  bool second_order_correction();
  void lagrangian_change();  // y_ = grad L(x_trial_) - grad L(x_) with lambda_, mu_
  void bfgs_update();        // from s_, y_ and Bs_ = B s_ (Powell-damped), or the stagewise model's update
  SqpResult finish(SqpStatus status, double f, Eigen::Ref<Eigen::VectorXd> x);
  void keep_best(const Eigen::VectorXd& x, const Eigen::VectorXd& c, double f, const Eigen::VectorXd& h);

  int n_, m_, p_, r_;
  SqpSolverSettings settings_;
  SqpResult result_;  // of the solve under way
  LinearRows rows_;   // the problem's, during solve()
  DenseQp qp_, elastic_qp_, soc_qp_;
  Eigen::MatrixXd B_, B0_, H_elastic_, jac_, jac_trial_, hjac_, hjac_trial_, qp_rows_, empty_rows_, identity_;
  LowerInverseFactor factor_;
  StagewiseHessian stagewise_;   // active with a structure of two or more stages
  Eigen::MatrixXd Q_;            // the problem's constant Hessian
  Eigen::MatrixXd G_, G_trial_;  // the stage objective gradients at x_ and x_trial_ (stagewise only)
  bool factor_current_ = false;
  int updates_since_factor_ = 0;
  Eigen::VectorXd x_, x_trial_, d_, grad_, grad_trial_, c_, c_trial_, h_, h_trial_, g_elastic_, neg_c_, jd_, hd_;
  Eigen::VectorXd bounds_lower_, bounds_upper_, d_lower_, d_upper_, d_row_lower_, d_row_upper_, row_x_, row_work_,
      empty_vec_;
  Eigen::VectorXd lambda_, mu_, sigma_, lambda_bounds_, penalties_, row_penalties_, ineq_penalties_;
  Eigen::VectorXd s_, y_, Bs_, soc_zero_, soc_step_;
  Eigen::VectorXd best_x_, best_c_, c_result_;
  double best_violation_ = 0.0, best_ineq_ = 0.0, best_f_ = 0.0;
  bool c_result_valid_ = false;
  bool elastic_ = false, relaxed_ = false, elastic_restarted_ = false, retried_ = false;
  int merit_rows_from_ = 0;  // the rows the merit counts (the droppable ones are left out once dropped)
};

}  // namespace holotrack::solvers
