#include "support/newton_bound.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/solvers/dense_qp.hpp"
#include "holotrack/solvers/lower_inverse_factor.hpp"
#include "holotrack/solvers/sqp.hpp"

namespace holotrack::bench {
namespace {

constexpr int kMaxIterations = 30;
using Sqp = solvers::SqpSolver;  // its stopping test's ratios

// The exact-Hessian SQP on one program (header). Allocates freely: it is a measurement, not a control step.
class NewtonSqp {
 public:
  NewtonSqp(control::HorizonProblem& nlp, double tolerance, double rho)
      : nlp_(nlp),
        tol_(tolerance),
        rho_(rho),
        n_(nlp.variables()),
        m_(nlp.equalities()),
        p_(nlp.inequalities()),
        qp_(n_, m_, nlp.rows()),
        factor_(n_),
        lambda_(Eigen::VectorXd::Zero(m_)) {}

  // The multipliers of the state before, one stage on (the last stage's repeated), as the plan is shifted.
  void shift_multipliers() {
    const int per_stage = m_ / nlp_.stages();
    if (per_stage == 0 || nlp_.stages() < 2) return;
    lambda_.head(m_ - per_stage) = lambda_.tail(m_ - per_stage).eval();
  }

  // QPs taken until the stopping test holds; 0 when it does not within kMaxIterations or a QP fails.
  int solve(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, Eigen::VectorXd u) {
    Eigen::VectorXd grad(n_), c(m_), h(p_), d(n_);
    Eigen::MatrixXd jac(m_, n_), hjac(p_, n_);
    nlp_.evaluate_all(u, grad, c, jac, h, hjac);
    for (int it = 1; it <= kMaxIterations; ++it) {
      const Eigen::MatrixXd B = convex_hessian(u, jac);
      if (!factor_.factorise(B)) return 0;
      const Eigen::VectorXd row_x = nlp_.row_matrix() * u;
      const Eigen::VectorXd row_lower = nlp_.row_lower() - row_x, row_upper = nlp_.row_upper() - row_x;
      const Eigen::VectorXd d_lower = lower - u, d_upper = upper - u, neg_c = -c;
      const solvers::QpInfo info = qp_.solve_with_inverse_factor(
          factor_.matrix(), B, grad, jac, neg_c, nlp_.row_matrix(), row_lower, row_upper, d_lower, d_upper, d);
      if (info.status != solvers::QpStatus::Solved) return 0;
      if (d.lpNorm<Eigen::Infinity>() <= Sqp::step_ratio * tol_ && c.lpNorm<Eigen::Infinity>() <= tol_) return it;
      lambda_ = qp_.equality_multipliers();
      u += d;
      nlp_.evaluate_all(u, grad, c, jac, h, hjac);
      // The Lagrangian's gradient at u + d with the QP's multipliers (DenseQp's signs).
      const Eigen::VectorXd kkt = grad - jac.transpose() * lambda_ -
                                  nlp_.row_matrix().transpose() * qp_.row_multipliers() - qp_.bound_multipliers();
      if (c.lpNorm<Eigen::Infinity>() <= tol_ && kkt.lpNorm<Eigen::Infinity>() <= Sqp::dual_ratio * tol_) return it;
    }
    return 0;
  }

 private:
  Eigen::VectorXd lagrangian_gradient(const Eigen::VectorXd& u) {
    Eigen::VectorXd grad(n_), c(m_), h(p_);
    Eigen::MatrixXd jac(m_, n_), hjac(p_, n_);
    nlp_.evaluate_all(u, grad, c, jac, h, hjac);
    return grad - jac.transpose() * lambda_;  // no inequalities (count_newton_iterations)
  }

  // Central differences with a step of 1e-6 rad/s: truncation ~1e-12 and rounding ~1e-10 of the gradient's scale,
  // far below the curvature's 1e-3..1e-1.
  Eigen::MatrixXd convex_hessian(const Eigen::VectorXd& u, const Eigen::MatrixXd& jac) {
    constexpr double step = 1e-6;
    Eigen::MatrixXd H(n_, n_);
    Eigen::VectorXd x = u;
    for (int j = 0; j < n_; ++j) {
      x[j] = u[j] + step;
      const Eigen::VectorXd plus = lagrangian_gradient(x);
      x[j] = u[j] - step;
      H.col(j) = (plus - lagrangian_gradient(x)) / (2.0 * step);
      x[j] = u[j];
    }
    H = (0.5 * (H + H.transpose())).eval();
    H.noalias() += rho_ * jac.transpose() * jac;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
    const double floor = 1e-6 * eig.eigenvalues().cwiseAbs().maxCoeff();
    return eig.eigenvectors() * eig.eigenvalues().cwiseMax(floor).asDiagonal() * eig.eigenvectors().transpose();
  }

  control::HorizonProblem& nlp_;
  double tol_, rho_;
  int n_, m_, p_;
  solvers::DenseQp qp_;
  solvers::LowerInverseFactor factor_;
  Eigen::VectorXd lambda_;
};

}  // namespace

void count_newton_iterations(benchmark::State& state, const task::TrackingProblem& problem,
                             const control::SqpSettings& settings, const std::vector<LoopState>& states,
                             const std::vector<Eigen::VectorXd>& starts, double rho) {
  control::HorizonProblem nlp(problem, settings);
  if (nlp.inequalities() > 0) {  // the QP above has no rows for them
    state.SkipWithError("count_newton_iterations: a program with inequalities");
    return;
  }
  NewtonSqp newton(nlp, settings.tolerance, rho);
  control::SqpController sqp(problem, settings);
  control::Command cmd(problem.dof());
  const int nu = nlp.variables();
  Eigen::VectorXd lower(nu), upper(nu);
  std::size_t k = 0;
  long iterations = 0, converged = 0, quasi_newton = 0, steps = 0;
  for (auto _ : state) {
    const LoopState& s = states[k];
    nlp.set_step(s.theta, s.t_s, s.u_prev, lower, upper);
    if (k > 0) newton.shift_multipliers();
    const int it = newton.solve(lower, upper, starts[k].cwiseMax(lower).cwiseMin(upper));
    iterations += it > 0 ? it : kMaxIterations;
    converged += it > 0;
    sqp.step(s.theta, s.t_s, s.u_prev, cmd);
    quasi_newton += cmd.info.iterations;
    ++steps;
    k = (k + 1) % states.size();
  }
  state.counters["newton_iterations"] = double(iterations) / double(steps);
  state.counters["newton_converged_fraction"] = double(converged) / double(steps);
  state.counters["quasi_newton_iterations"] = double(quasi_newton) / double(steps);
}

}  // namespace holotrack::bench
