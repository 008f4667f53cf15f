#pragma once
// A partitioned quasi-Newton model of the Lagrangian's Hessian for a program with a stage structure (StageStructure:
// the receding horizon of control/horizon_problem.hpp). Stage k's non-quadratic terms depend on x only through
// z_k = E_k x = (v_k, x_k), v_k = x_0 + ... + x_k (for k = 0 through z_0 = x_0 alone), so the Hessian of the
// Lagrangian is
//   Q + sum_k E_k' H_k E_k,
// Q the exact Hessian of the quadratic terms and H_k that of stage k's Lagrangian in z_k (2b x 2b, b x b for k = 0).
// The model keeps one damped-BFGS matrix B_k per stage in place of H_k (the partitioned quasi-Newton update of
// Griewank & Toint): every SQP iteration gives each stage its own pair, s_k = E_k s and y_k = the change of stage k's
// Lagrangian gradient in z_k, where a dense BFGS matrix of the whole program takes one pair. When the caller's plan
// moves one stage on, B_k takes stage k+1's matrix, as the plan does its commands.
//
// B_k starts at diag(0, mu I): with stage 0's mu I the assembled model starts at Q + mu I, the dense model's B_0.
// Each B_k takes Powell's damped BFGS update (0.2 s'Bs), except that a stage whose pair has s_k'y_k <= 0 keeps its
// matrix: a stage's Lagrangian can curve downwards (w is maximised) where the sum over the stages does not, and
// damping that into B_k would shrink it fivefold an iteration along s_k (docs/methods.md, "The SQP's rules").
//
// Real-time use: the constructor allocates; the rest allocates nothing and throws nothing.
#include <Eigen/Core>

#include "holotrack/solvers/smooth_problem.hpp"

namespace holotrack::solvers {

class StagewiseHessian {
 public:
  StagewiseHessian() = default;  // no stages: inactive
  explicit StagewiseHessian(const StageStructure& structure);

  bool active() const { return N_ > 0; }
  const StageStructure& structure() const { return structure_; }

  // Every B_k back to its start (header).
  void reset(double mu) noexcept;
  // Stage k's pairs from the step s and the two evaluations' data (suffix 0: at x, 1: at x + s): the objective's
  // stage gradients G (block x stages, SmoothProblem::stage_objective_gradients), the equality Jacobian J (m x n) and
  // the inequality Jacobian H (p x n, p may be 0), with the multipliers lambda and mu of L = f - lambda'c - mu'h.
  void update(const Eigen::VectorXd& s, const Eigen::MatrixXd& G0, const Eigen::MatrixXd& G1, const Eigen::MatrixXd& J0,
              const Eigen::MatrixXd& J1, const Eigen::VectorXd& lambda, const Eigen::MatrixXd& H0,
              const Eigen::MatrixXd& H1, const Eigen::VectorXd& mu) noexcept;
  // The plan moved one stage on: B_k <- B_k+1 (B_0 <- stage 1's matrix on x_1 with x_0 fixed), the last keeps its own.
  void shift() noexcept;
  // B = Q + sum_k E_k' B_k E_k (n x n).
  void assemble(const Eigen::MatrixXd& Q, Eigen::MatrixXd& B) noexcept;

  // B_k (2b x 2b in (v_k, x_k); for k = 0 the top-left b x b block is B_0 and the rest is zero).
  auto stage(int k) const { return B_.middleCols(k * 2 * b_, 2 * b_); }

 private:
  void update_stage(int k, int size) noexcept;  // B_k's leading size x size block from s_, y_
  void restart_stage(int k) noexcept;           // B_k at its start (header)

  StageStructure structure_;
  int N_ = 0, b_ = 0;
  double mu_ = 1.0;
  Eigen::MatrixXd B_;  // 2b x 2b N: B_0 | B_1 | ...
  Eigen::VectorXd s_, y_, Bs_, v_;
  Eigen::MatrixXd sum_;  // b x b: sum_k>=m of the v blocks
};

}  // namespace holotrack::solvers
