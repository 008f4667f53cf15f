#pragma once
// The elastic form of an SQP step with distance inequalities: when the tracking equalities and d(theta + uT) >= d_s
// cannot all hold (the path runs through the keep-out zone), the equalities move into the objective,
//   min f(u) + rho/2 |c(u)|^2   s.t.  h(u) >= 0,  lower <= u <= upper,
// so the command tracks as closely as the obstacles allow (as the QP's elastic problem does with its dampers).
#include <Eigen/Core>

#include "holotrack/solvers/smooth_problem.hpp"

namespace holotrack::control {

class ElasticStepProblem final : public solvers::SmoothProblem {
 public:
  ElasticStepProblem(solvers::SmoothProblem& inner, double rho)
      : inner_(inner), rho_(rho), c_(inner.equalities()), jac_(inner.equalities(), inner.variables()) {}
  int variables() const override { return inner_.variables(); }
  int equalities() const override { return 0; }
  int inequalities() const override { return inner_.inequalities(); }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> grad, Eigen::Ref<Eigen::VectorXd>,
                  Eigen::Ref<Eigen::MatrixXd>) override {
    const double f = inner_.evaluate(u, grad, c_, jac_);
    last_violation_ = c_.lpNorm<Eigen::Infinity>();
    grad.noalias() += rho_ * (jac_.transpose() * c_);
    return f + 0.5 * rho_ * c_.squaredNorm();
  }
  // |c|_inf at the last evaluated point (NloptSlsqp evaluates its returned point last).
  double last_equality_violation() const { return last_violation_; }
  void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> h,
                             Eigen::Ref<Eigen::MatrixXd> jacobian) override {
    inner_.evaluate_inequalities(u, h, jacobian);
  }

 private:
  solvers::SmoothProblem& inner_;
  double rho_;
  Eigen::VectorXd c_;
  Eigen::MatrixXd jac_;
  double last_violation_ = 0.0;
};

}  // namespace holotrack::control
