#pragma once
// One working set of the horizon's QP subproblem solved over the stages (docs/performance.md, "A stagewise QP at
// these sizes"): the equality-constrained QP
//   min 0.5 d'Bd + g'd   s.t.   W d = w
// of an active-set method's working set (the linearised equalities, the active rows and bounds as equalities), by a
// Riccati recursion with stage constraints. It is what a warm-started active-set QP over the stages pays at its start
// and at each change of its active set, where the dense QP (solvers::DenseQp) rotates its inverse factor through all
// the equalities.
//
// The variables d = (u_0, ..., u_N-1) are increments of 7 joints and v_k = u_0 + ... + u_k their sums. Stage k's state
// is x_k = (v_k-1, u_k-1), with x_0 = 0, its input u_k, and x_k+1 = (v_k-1 + u_k, u_k). The structure it needs:
// - B banded in the sums: D'BD (u = D v) has no block farther than two from its diagonal (the stagewise Hessian
//   model's blocks reach one, the smoothing term two). solve() reads only the band; off_band_in_sums() measures the
//   rest.
// - Every row of W local to a stage: a_v'v_k-1 + a_p'u_k-1 + a_u'u_k, k the last block it reaches, i.e. its blocks
//   before k-1 all equal (the program's equalities, joint-limit rows, trust rows and bounds all are).
// - At most 7 rows a stage, independent in u_k (a_u of full row rank), so that u_k can meet them.
// solve() returns false when a row is not local or a stage's rows are too many or dependent.
//
// Per stage: Huu = the stage's and the cost-to-go's curvature in u_k (positive definite), Huu^-1 by Cholesky, the
// stage rows' Schur complement E Huu^-1 E' by Cholesky, u_k = K_k x_k + kappa_k, lambda_k = L_k x_k + l_k, and the
// quadratic cost-to-go P_k, p_k. Allocates nothing after construction.
#include <Eigen/Core>
#include <vector>

#include "support/riccati_pass.hpp"  // the stage dimensions: StateMatrix, InputMatrix, CrossMatrix, ...

namespace holotrack::bench {

class StageKkt {
 public:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  explicit StageKkt(int stages);

  // d (7 N) and the multipliers of W's rows (B d + g = W' lambda) on success.
  bool solve(const Eigen::MatrixXd& B, const Eigen::VectorXd& g, const RowMatrix& W, const Eigen::VectorXd& w,
             Eigen::VectorXd& d, Eigen::VectorXd& lambda);

 private:
  // A stage's rows are kept 7 high, the rows past `rows` zero: every product is fixed-size, and the Schur complement
  // is completed by I to a 7 x 7 matrix with the same Cholesky factor on its leading block.
  struct Stage {
    StateMatrix Hxx;
    CrossMatrix Hux;
    InputMatrix Huu;
    InputVector gu;
    int rows = 0;
    int row_index[7] = {};
    InputMatrix E;  // a_u'
    CrossMatrix D;  // (a_v', a_p')
    InputVector e;
    CrossMatrix K;  // u_k = K x_k + kappa
    InputVector kappa;
    CrossMatrix L;  // lambda_k = L x_k + l
    InputVector l;
  };
  bool assign_rows(const RowMatrix& W, const Eigen::VectorXd& w);
  void stage_costs(const Eigen::MatrixXd& B, const Eigen::VectorXd& g);
  bool backward();

  int N_;
  std::vector<Stage> stages_;
};

// max |block (i, j) of D'BD| over |i - j| > 2, relative to max |B|: 0 up to rounding for the horizon's B.
double off_band_in_sums(const Eigen::MatrixXd& B);

}  // namespace holotrack::bench
