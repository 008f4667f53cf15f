#pragma once
// A smooth equality-constrained problem with exact first derivatives, shared by the SQP backends:
//   minimise f(x)  subject to  c(x) = 0,  lower <= x <= upper.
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
};

}  // namespace holotrack::solvers
