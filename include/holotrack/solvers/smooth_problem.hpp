#pragma once
// A smooth equality-constrained problem with exact first derivatives, shared by the SQP backends:
//   minimise f(x)  subject to  c(x) = 0,  lower <= x <= upper  [, h(x) >= 0].
#include <Eigen/Core>

namespace holotrack::solvers {

class SmoothProblem {
 public:
  virtual ~SmoothProblem() = default;
  virtual int variables() const = 0;
  virtual int equalities() const = 0;
  // Returns f(x); fills grad (n), c (m) and jacobian (m x n). Must not allocate.
  virtual double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                          Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) = 0;
  // Optional inequalities h(x) >= 0 (p rows, 0 by default). NloptSlsqp takes them, and SqpSolver when constructed
  // with their count.
  virtual int inequalities() const { return 0; }
  // Fills h (p) and its Jacobian (p x n) at x. Must not allocate.
  virtual void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& /*x*/, Eigen::Ref<Eigen::VectorXd> /*h*/,
                                     Eigen::Ref<Eigen::MatrixXd> /*jacobian*/) {}
};

}  // namespace holotrack::solvers
