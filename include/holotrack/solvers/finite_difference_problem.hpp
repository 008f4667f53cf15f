#pragma once
// A SmoothProblem whose derivatives are central differences of another problem's f and c, as the thesis'
// pyOpt SLSQP obtained them: with h_j = relative_step * max(1, |x_j|),
//   grad_j = (f(x + h_j e_j) - f(x - h_j e_j)) / (2 h_j),   J(:, j) = (c(x + h_j e_j) - c(x - h_j e_j)) / (2 h_j).
// Each evaluate() costs 2n + 1 evaluations of the wrapped problem (whose own derivatives are discarded).
// Truncation error ~h^2 |f'''| / 6, roundoff ~eps |f| / h: h = 1e-6 balances them for |f| ~ 1 and x ~ 1.
// The points x +- h_j e_j may lie outside the caller's bounds: the wrapped problem must be defined there.
#include <Eigen/Core>

#include "holotrack/solvers/smooth_problem.hpp"

namespace holotrack::solvers {

class FiniteDifferenceProblem final : public SmoothProblem {
 public:
  // Allocates every buffer; `exact` must outlive this object. relative_step > 0.
  explicit FiniteDifferenceProblem(SmoothProblem& exact, double relative_step = 1e-6);

  int variables() const override { return n_; }
  int equalities() const override { return m_; }
  // f(x) and c(x) from the wrapped problem, grad and jacobian by central differences. No allocation.
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                  Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) override;

  // Evaluations of the wrapped problem since construction.
  long inner_evaluations() const { return inner_evaluations_; }

 private:
  SmoothProblem& exact_;
  int n_, m_;
  double relative_step_;
  long inner_evaluations_ = 0;
  Eigen::VectorXd x_, grad_scratch_, c_plus_, c_minus_;
  Eigen::MatrixXd jacobian_scratch_;
};

}  // namespace holotrack::solvers
