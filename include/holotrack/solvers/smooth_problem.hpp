#pragma once
// A smooth constrained problem with exact first derivatives, shared by the SQP backends:
//   minimise f(x)  subject to  c(x) = 0,  lower <= x <= upper,  h(x) >= 0,  row_lower <= R x <= row_upper,
// with R a constant matrix (linear rows; the leading `droppable` ones may be dropped when the QP subproblem
// cannot meet them all, e.g. the trust box between the stages of a receding horizon).
#include <Eigen/Core>

namespace holotrack::solvers {

// Views of a problem's constant linear rows (none by default). The pointers stay valid while the problem lives.
struct LinearRows {
  const Eigen::MatrixXd* matrix = nullptr;  // rows x n
  const Eigen::VectorXd* lower = nullptr;   // -inf for a free side
  const Eigen::VectorXd* upper = nullptr;   // +inf for a free side
  int droppable = 0;                        // the first `droppable` rows
  int count() const { return matrix ? static_cast<int>(matrix->rows()) : 0; }
};

// The stage structure of a condensed multi-stage program (none by default): x = [x_0; ...; x_N-1] in `stages` blocks
// of `block` variables, and every non-quadratic term belongs to one stage k and depends on x only through
// v_k = x_0 + ... + x_k and x_k: the objective's such terms through v_k alone, stage k's `equalities` rows (rows
// k * equalities ...) and `inequalities` rows (likewise) through both, so that their Jacobian blocks (k, j < k) are
// equal (d/dv_k) and block (k, k) adds d/dx_k. The SQP then models the Lagrangian's Hessian stage by stage
// (StagewiseHessian).
struct StageStructure {
  int stages = 0, block = 0, equalities = 0, inequalities = 0;
  bool operator==(const StageStructure&) const = default;
};

class SmoothProblem {
 public:
  virtual ~SmoothProblem() = default;
  virtual int variables() const = 0;
  virtual int equalities() const = 0;
  // Returns f(x); fills grad (n), c (m) and jacobian (m x n). Must not allocate.
  virtual double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                          Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) = 0;
  // Optional inequalities h(x) >= 0 (p rows, 0 by default).
  virtual int inequalities() const { return 0; }
  // Fills h (p) and its Jacobian (p x n) at x. Must not allocate.
  virtual void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& /*x*/, Eigen::Ref<Eigen::VectorXd> /*h*/,
                                     Eigen::Ref<Eigen::MatrixXd> /*jacobian*/) {}
  // Both at once (a problem whose equalities and inequalities share work overrides it). Must not allocate.
  virtual double evaluate_all(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                              Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian,
                              Eigen::Ref<Eigen::VectorXd> h, Eigen::Ref<Eigen::MatrixXd> h_jacobian) {
    const double f = evaluate(x, grad, c, jacobian);
    if (h.size() > 0) evaluate_inequalities(x, h, h_jacobian);
    return f;
  }
  virtual LinearRows linear_rows() const { return {}; }
  // Adds the exact Hessian of f's quadratic terms, if any, to B (n x n): the SQP's starting Hessian model.
  virtual void add_constant_hessian(Eigen::Ref<Eigen::MatrixXd> /*B*/) const {}
  virtual StageStructure stage_structure() const { return {}; }
  // With a stage structure: the gradient in v_k of stage k's non-quadratic objective terms at the last evaluate_all()
  // (block x stages, column k). Must not allocate.
  virtual void stage_objective_gradients(Eigen::Ref<Eigen::MatrixXd> /*G*/) const {}
};

}  // namespace holotrack::solvers
