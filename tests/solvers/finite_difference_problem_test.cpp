// FiniteDifferenceProblem against exact derivatives: a closed-form problem whose derivatives are written by
// hand, and the SQP step problem of the thesis 4.5 case (exact derivatives, themselves checked elsewhere).
// Both backends then reach the same step solution with differenced derivatives as with exact ones.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/solvers/finite_difference_problem.hpp"
#include "holotrack/solvers/nlopt_slsqp.hpp"
#include "holotrack/solvers/sqp.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

// f = sin(x0) x1^2 + exp(x2),  c = [x0 x1 - 1, x2^3 + x0], with derivatives by hand.
class ClosedForm final : public solvers::SmoothProblem {
 public:
  int variables() const override { return 3; }
  int equalities() const override { return 2; }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                  Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jac) override {
    grad << std::cos(x[0]) * x[1] * x[1], 2.0 * std::sin(x[0]) * x[1], std::exp(x[2]);
    c << x[0] * x[1] - 1.0, x[2] * x[2] * x[2] + x[0];
    jac << x[1], x[0], 0.0, 1.0, 0.0, 3.0 * x[2] * x[2];
    return std::sin(x[0]) * x[1] * x[1] + std::exp(x[2]);
  }
};

TEST(FiniteDifferenceProblem, MatchesHandWrittenDerivatives) {
  ClosedForm exact;
  solvers::FiniteDifferenceProblem fd(exact);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::VectorXd x(3), g(3), gf(3), c(2), cf(2);
  Eigen::MatrixXd J(2, 3), Jf(2, 3);
  double worst = 0.0;
  const int trials = test::scaled_count(200);
  for (int t = 0; t < trials; ++t) {
    x << u(rng), u(rng), u(rng);
    const double f = exact.evaluate(x, g, c, J);
    const double ff = fd.evaluate(x, gf, cf, Jf);
    EXPECT_EQ(f, ff);  // values pass through unchanged
    EXPECT_EQ(c, cf);
    // h = 1e-6 max(1, |x|) <= 2e-6: truncation h^2 |d3| / 6 <= 1e-11 (|d3| <= ~20 for |x| <= 2), roundoff
    // eps |f| / h <= 2.2e-16 * 20 / 1e-6 ~ 5e-9: 2e-8 absolute on derivatives of order 1..20.
    const double err = std::max((g - gf).lpNorm<Eigen::Infinity>(), (J - Jf).lpNorm<Eigen::Infinity>());
    EXPECT_LT(err, 2e-8) << "x = " << x.transpose();
    worst = std::max(worst, err);
  }
  EXPECT_EQ(fd.inner_evaluations(), trials * (2 * 3 + 1));
  std::cout << "[ max err  ] central differences vs hand-written derivatives: " << worst << "\n";
}

control::SqpSettings thesis_settings() {
  control::SqpSettings s;
  s.alpha = 0.9;
  s.epsilon_radps = 0.5;
  return s;
}

TEST(FiniteDifferenceProblem, MatchesTheExactDerivativesOfTheSqpStepProblem) {
  const auto p = test::thesis_4_5_problem();
  control::HorizonProblem nlp(p, thesis_settings());
  solvers::FiniteDifferenceProblem fd(nlp);
  std::mt19937 rng(5);
  const int n = 7, m = nlp.equalities();
  Eigen::VectorXd lower(n), upper(n), g(n), gf(n), c(m), cf(m);
  Eigen::MatrixXd J(m, n), Jf(m, n);
  double worst = 0.0;
  for (int t = 0; t < test::scaled_count(100); ++t) {
    const Eigen::VectorXd theta = test::random_configuration(rng, *p.robot);
    nlp.set_step(theta, 0.05 * t, Eigen::VectorXd::Random(n), lower, upper);
    const Eigen::VectorXd u = Eigen::VectorXd::Random(n);
    nlp.evaluate(u, g, c, J);
    fd.evaluate(u, gf, cf, Jf);
    // u enters through theta + uT (T = 0.05): derivatives are O(T) = 0.05, third derivatives O(T^3), so
    // truncation is negligible; roundoff is that of the tracking rows, tip positions of ~1 m rounded to a few
    // ulps over ~10 frames: ~10 * 2.2e-16 * 1 m / 1e-6 ~ 2e-9. 5e-9 absolute is 1e-7 of the derivatives' size.
    const double err = std::max((g - gf).lpNorm<Eigen::Infinity>(), (J - Jf).lpNorm<Eigen::Infinity>());
    EXPECT_LT(err, 5e-9);
    worst = std::max(worst, err);
  }
  std::cout << "[ max err  ] central differences vs exact SQP step derivatives: " << worst << "\n";
}

TEST(FiniteDifferenceProblem, BothBackendsReachTheExactDerivativeSolution) {
  const auto p = test::thesis_4_5_problem();
  control::HorizonProblem nlp(p, thesis_settings());
  solvers::FiniteDifferenceProblem fd(nlp);
  const int n = 7, m = nlp.equalities();
  Eigen::VectorXd lower(n), upper(n);
  const Eigen::VectorXd theta = test::table_4_2_start(), u_prev = Eigen::VectorXd::Zero(n);
  nlp.set_step(theta, 0.0, u_prev, lower, upper);
  solvers::SqpSolverSettings settings;
  settings.tolerance = 1e-10;
  solvers::SqpSolver exact_solver(n, m, settings), fd_solver(n, m, settings);
  solvers::NloptSlsqp slsqp(n, m, 1e-10, 2000);
  Eigen::VectorXd u_exact = u_prev, u_fd = u_prev, u_slsqp = u_prev;
  ASSERT_EQ(exact_solver.solve(nlp, lower, upper, u_exact).status, solvers::SqpStatus::Converged);
  ASSERT_EQ(fd_solver.solve(fd, lower, upper, u_fd).status, solvers::SqpStatus::Converged);
  const auto r = slsqp.solve(fd, lower, upper, u_slsqp);
  ASSERT_NE(r.status, solvers::SqpStatus::Failed);
  // Derivative errors ~1e-9 (above) move the KKT point by about that over the curvature: the answers agree
  // to 1e-7 rad/s (1e-6 for SLSQP, which stops on its x tolerance), joint 7 aside (it moves neither f nor c:
  // its optimal command is not unique).
  Eigen::VectorXd d_fd = u_fd - u_exact, d_slsqp = u_slsqp - u_exact;
  d_fd[6] = d_slsqp[6] = 0.0;
  EXPECT_LT(d_fd.lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_LT(d_slsqp.lpNorm<Eigen::Infinity>(), 1e-6);
}

}  // namespace
}  // namespace holotrack
