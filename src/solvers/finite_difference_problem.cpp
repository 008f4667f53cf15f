#include "holotrack/solvers/finite_difference_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace holotrack::solvers {

FiniteDifferenceProblem::FiniteDifferenceProblem(SmoothProblem& exact, double relative_step)
    : exact_(exact),
      n_(exact.variables()),
      m_(exact.equalities()),
      relative_step_(relative_step),
      x_(Eigen::VectorXd::Zero(n_)),
      grad_scratch_(Eigen::VectorXd::Zero(n_)),
      c_plus_(Eigen::VectorXd::Zero(m_)),
      c_minus_(Eigen::VectorXd::Zero(m_)),
      jacobian_scratch_(Eigen::MatrixXd::Zero(m_, n_)) {
  if (!(relative_step > 0.0) || !std::isfinite(relative_step))
    throw std::invalid_argument("FiniteDifferenceProblem: relative_step must be positive and finite");
}

double FiniteDifferenceProblem::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                                         Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const double f = exact_.evaluate(x, grad_scratch_, c, jacobian_scratch_);
  x_ = x;
  for (int j = 0; j < n_; ++j) {
    const double h = relative_step_ * std::max(1.0, std::abs(x[j]));
    x_[j] = x[j] + h;
    const double f_plus = exact_.evaluate(x_, grad_scratch_, c_plus_, jacobian_scratch_);
    x_[j] = x[j] - h;
    const double f_minus = exact_.evaluate(x_, grad_scratch_, c_minus_, jacobian_scratch_);
    x_[j] = x[j];
    const double width = (x[j] + h) - (x[j] - h);  // the step actually taken, after rounding of x +- h
    grad[j] = (f_plus - f_minus) / width;
    jacobian.col(j) = (c_plus_ - c_minus_) / width;
  }
  inner_evaluations_ += 2 * n_ + 1;
  return f;
}

}  // namespace holotrack::solvers
