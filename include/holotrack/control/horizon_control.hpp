#pragma once
// The receding-horizon SQP (docs/methods.md, "Receding-horizon SQP"): at each period the N-stage program of
// HorizonProblem is solved by an SQP on DenseQp with a damped-BFGS Hessian of the Lagrangian (started from
// mu I + the exact Hessian of the quadratic terms, kept from step to step and shifted by one stage with the plan),
// the l1 merit function and a backtracking line search, an elastic mode when the linearised equalities cannot all be met, and a warm start from the previous
// solution shifted by one stage. The first command u_0 is applied.
// Enforced obstacles: the distance inequalities h(U) >= 0 of every stage (HorizonProblem) are linearised as QP rows
// h + H d >= 0 beside the constant rows, enter the Lagrangian of the BFGS update (multipliers mu) and the l1 merit
// (pi sum max(0, -h_i)), and stay hard in the elastic mode; where even they cannot be met they may only not get
// worse (h + H d >= min(h, 0)) and the violated ones are pulled back by 0.5 rho_h (h_i + H_i d)^2, as in
// solvers::SqpSolver. With them the elastic iterations update B too (on the elastic Lagrangian; B restarted at a
// step's first elastic iteration and when the elastic QP fails, docs/methods.md says why). When the iterations stop
// short of convergence the plan returned is the last accepted one unless an earlier iterate violated the distances less. With N = 1 it is the one-step SQP of eq 3.83
// (used for the objectives other than eq 3.83's, SqpObjectiveWeights).
#include <Eigen/Core>
#include <chrono>
#include <memory>

#include "holotrack/control/controller.hpp"
#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/control/settings.hpp"
#include "holotrack/solvers/dense_qp.hpp"
#include "holotrack/solvers/lower_inverse_factor.hpp"

namespace holotrack::control {

struct HorizonResult {
  enum class Status { Converged, Infeasible, MaxIterations, TimeLimit, Failed } status = Status::Failed;
  int iterations = 0;
  int qp_iterations = 0;
  double objective = 0.0;
  double constraint_violation = 0.0;  // |c(U)|_inf over all stages
  double last_step = 0.0;             // |d|_inf of the last QP step
  bool elastic = false;
  bool shifted_start = false;         // started from the previous solution shifted by one stage
  bool trust_relaxed = false;         // the rows could not be met: the trust box between stages was dropped
};

class HorizonSqpController final : public Controller {
 public:
  // Throws holotrack::Error when the settings are invalid.
  HorizonSqpController(task::TrackingProblem problem, SqpSettings settings);

  std::string name() const override;
  void step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, const Eigen::Ref<const Eigen::VectorXd>& u_prev,
            Command& command) noexcept override;
  void reset() noexcept override;

  // Of the last step, for tests and logs.
  const HorizonResult& last_result() const { return result_; }
  const Eigen::VectorXd& plan() const { return x_; }  // U = [u_0; ...; u_N-1]
  const Eigen::VectorXd& last_lower() const { return lower_; }
  const Eigen::VectorXd& last_upper() const { return upper_; }
  HorizonProblem& horizon_problem() { return nlp_; }

  // A feasible iterate (|c|_inf <= tolerance) stops when the QP step |d|_inf is below step_ratio * tolerance
  // (1e-7 rad/s at the default tolerance 1e-10; the BFGS step, not the distance to the optimum).
  static constexpr double step_ratio = 1e3;
  // Or, without another QP, after a full step that leaves |c|_inf <= tolerance and the Lagrangian's gradient (with
  // the QP's multipliers) below dual_ratio * tolerance: 5e-5 at tolerance 1e-6, 5e-9 at 1e-10. A first-order test,
  // not the step test in other units: B is flat along some directions of the equalities' null space (down to mu),
  // where the next BFGS step would be 3-500x the gradient (measured on the 4.5 study; docs/performance.md).
  static constexpr double dual_ratio = 50.0;
  static constexpr double elastic_weight = 1e6;  // rho of the elastic QP, 0.5 rho |J d + c|^2

 private:
  void solve(double deadline_us, const std::chrono::steady_clock::time_point& start) noexcept;
  bool qp_step();  // d from the QP (or its elastic form); false when both fail
  double row_violation(const Eigen::Ref<const Eigen::VectorXd>& row_x) const noexcept;  // |r|_1 of the rows
  void reset_hessian() noexcept;
  void shift_hessian() noexcept;
  void bfgs_update() noexcept;  // from s_, y_ and Bs_ = B s_
  // The distance inequalities (none without enforced obstacles):
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& grad, Eigen::VectorXd& c, Eigen::MatrixXd& jac, Eigen::VectorXd& h,
                  Eigen::MatrixXd& h_jac) noexcept;
  double inequality_violation(const Eigen::VectorXd& h) const noexcept;  // max(0, -min h), 0 without inequalities
  double inequality_violation_sum(const Eigen::VectorXd& h) const noexcept;  // sum max(0, -h_i)
  void inequality_rows() noexcept;        // the QP's rows h + H d >= 0 below the constant rows (qp_step)
  bool relax_inequality_rows() noexcept;  // "no worse than now" and the pull (elastic mode); false: none violated
  // Adds pi sum max(0, -h) to the merit at x and its directional derivative along d_ (pi from the multipliers).
  void add_inequality_merit(double& merit, double& slope) noexcept;
  void inequality_lagrangian_change() noexcept;  // y_ -= (H(x+) - H(x))' mu
  void elastic_bfgs_update() noexcept;           // the elastic iterations' BFGS pair, from x_ to x_trial_
  bool restart_for_elastic() noexcept;           // B reset at a step's first elastic iteration (true: solve again)
  void keep_best() noexcept;                     // after an accepted step: the least distance violation so far
  void restore_best(double& f) noexcept;          // at the end of an unconverged solve (x_, f and the values)

  task::TrackingProblem problem_;
  SqpSettings settings_;
  HorizonProblem nlp_;
  int nv_, ne_, nr_;
  solvers::DenseQp qp_, elastic_qp_;
  Eigen::MatrixXd B_;  // damped-BFGS model of the Lagrangian's Hessian, kept (shifted) from step to step
  Eigen::VectorXd s_, y_, Bs_;
  // F with F' B F = I, lower triangular: the QP's equality rows of stage k reach u_0..u_k only, so F' a is zero
  // beyond stage k and DenseQp folds them in with rotations within stages 0..k. Factorised when B is reset or
  // shifted (once per step), kept by its O(n^2) BFGS update in between.
  solvers::LowerInverseFactor factor_;
  bool factor_current_ = false;
  Eigen::MatrixXd jac_, jac_trial_, H_elastic_;
  Eigen::VectorXd x_, x_trial_, d_, grad_, grad_trial_, c_, c_trial_, g_elastic_, lambda_elastic_, neg_c_;
  Eigen::VectorXd lower_, upper_, row_lower_, row_upper_, d_lower_, d_upper_, d_row_lower_, d_row_upper_, row_x_, row_d_, row_trial_;
  Eigen::VectorXd u_safe_, last_command_;
  Eigen::MatrixXd empty_rows_;
  Eigen::VectorXd empty_vec_;
  double penalty_ = 0.0;  // nu of the l1 merit f + nu (|c|_1 + |r|_1)
  double row_penalty_ = 0.0;  // of |r|_1 in the elastic merit
  int merit_rows_from_ = 0;   // the rows the merit counts (the trust rows are left out when the QP dropped them)
  // Distance inequalities: their count, h and H at x and at the trial point, the QP's rows (the constant rows, then
  // H), the merit's penalty pi, whether the elastic QP relaxed them, and the best iterate for them.
  int ni_ = 0;
  Eigen::VectorXd h_, h_trial_, best_x_;
  Eigen::MatrixXd h_jac_, h_jac_trial_, qp_rows_;
  Eigen::VectorXd mu_elastic_;  // the elastic QP's multipliers of h (lambda_elastic_ above: of the equalities)
  double ineq_penalty_ = 0.0, best_ineq_ = 0.0;
  bool ineq_relaxed_ = false, elastic_restarted_ = false, qp_retried_ = false;
  bool have_plan_ = false;
  bool elastic_ = false;
  HorizonResult result_;
};

std::unique_ptr<Controller> make_horizon_controller(const task::TrackingProblem& problem, const SqpSettings& settings);

}  // namespace holotrack::control
