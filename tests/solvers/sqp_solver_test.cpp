// holotrack's own SQP on a closed-form moving problem: warm calls along a path (the quasi-Newton model kept between
// calls) reach the same answers as a fresh solver at every point (KKT checked independently), in fewer iterations
// than a solver whose model is reset before each call; a budget-limited call returns the best point it evaluated.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <vector>

#include "holotrack/solvers/sqp.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

// f = 0.5 |x - a(t)|^2 + 0.2 sum cos(x_i),  c = [x_0 + x_1^2 - 0.5 sin t,  x_2 x_3 - 0.3],  n = 5.
class MovingProblem final : public solvers::SmoothProblem {
 public:
  int variables() const override { return 5; }
  int equalities() const override { return 2; }
  double t = 0.0;
  std::vector<Eigen::VectorXd> evaluated;
  std::vector<double> values, violations;
  bool record = false;
  Eigen::VectorXd target() const {
    Eigen::VectorXd a(5);
    a << std::sin(t), std::cos(0.7 * t), 0.8 + 0.2 * std::sin(1.3 * t), 0.6, -0.4 * std::cos(t);
    return a;
  }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                  Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jac) override {
    const Eigen::VectorXd a = target();
    grad = (x - a) - 0.2 * x.array().sin().matrix();
    c << x[0] + x[1] * x[1] - 0.5 * std::sin(t), x[2] * x[3] - 0.3;
    jac.setZero();
    jac(0, 0) = 1.0, jac(0, 1) = 2.0 * x[1], jac(1, 2) = x[3], jac(1, 3) = x[2];
    const double f = 0.5 * (x - a).squaredNorm() + 0.2 * x.array().cos().sum();
    if (record) evaluated.push_back(x), values.push_back(f), violations.push_back(c.lpNorm<Eigen::Infinity>());
    return f;
  }
};

// Stationarity of the Lagrangian at x with least-squares multipliers (bounds inactive in this problem).
double kkt_residual(MovingProblem& p, const Eigen::VectorXd& x) {
  Eigen::VectorXd g(5), c(2);
  Eigen::MatrixXd J(2, 5);
  p.evaluate(x, g, c, J);
  const Eigen::VectorXd lambda = J.transpose().colPivHouseholderQr().solve(g);
  return std::max((J.transpose() * lambda - g).lpNorm<Eigen::Infinity>(), c.lpNorm<Eigen::Infinity>());
}

TEST(SqpSolver, WarmCallsMatchFreshSolvesInFewerIterations) {
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(5, -3.0), upper = Eigen::VectorXd::Constant(5, 3.0);
  solvers::SqpSolverSettings without;
  without.tolerance = 1e-10;
  solvers::SqpSolver warm(5, 2, without), plain(5, 2, without);
  MovingProblem p;
  Eigen::VectorXd x_warm = Eigen::VectorXd::Constant(5, 0.5), x_plain = x_warm;
  long iterations_warm = 0, iterations_plain = 0;
  const int steps = test::scaled_count(200);
  for (int k = 0; k < steps; ++k) {
    p.t = 0.02 * k;
    const auto rw = warm.solve(p, lower, upper, x_warm);
    plain.reset_hessian();  // the same start, without the model learnt on the calls before
    const auto rp = plain.solve(p, lower, upper, x_plain);
    ASSERT_EQ(rw.status, solvers::SqpStatus::Converged) << "k = " << k;
    ASSERT_EQ(rp.status, solvers::SqpStatus::Converged) << "k = " << k;
    if (k >= 3) iterations_warm += rw.iterations, iterations_plain += rp.iterations;
    // A fresh solver (B = I, no history) from the same start as the plain one.
    solvers::SqpSolver fresh(5, 2, without);
    Eigen::VectorXd x_fresh = x_plain;
    ASSERT_EQ(fresh.solve(p, lower, upper, x_fresh).status, solvers::SqpStatus::Converged);
    // The same isolated KKT point: each stops within a QP step of 1e3 tolerance = 1e-7 (or a Lagrangian gradient of
    // 50 tolerance) of it, over curvatures of order 1, so they differ by a few 1e-7 at most.
    EXPECT_LT((x_warm - x_fresh).lpNorm<Eigen::Infinity>(), 1e-6) << "k = " << k;
    EXPECT_LT(kkt_residual(p, x_warm), 1e-6) << "k = " << k;
    // The equality values the solver hands back are the problem's at the returned x, bit for bit.
    ASSERT_TRUE(warm.constraint_values_valid());
    Eigen::VectorXd g(5), c(2);
    Eigen::MatrixXd J(2, 5);
    p.evaluate(x_warm, g, c, J);
    EXPECT_EQ(warm.constraint_values(), c) << "k = " << k;
  }
  std::cout << "[ measured ] iterations per call: " << double(iterations_warm) / (steps - 3) << " warm, "
            << double(iterations_plain) / (steps - 3) << " with the model reset\n";
  EXPECT_LT(iterations_warm, iterations_plain);
}

TEST(SqpSolver, ABudgetLimitedCallReturnsTheBestPointItEvaluated) {
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(5, -3.0), upper = Eigen::VectorXd::Constant(5, 3.0);
  int checked = 0;
  for (int max_iterations : {1, 2, 3}) {
    solvers::SqpSolverSettings s;
    s.max_iterations = max_iterations;
    solvers::SqpSolver solver(5, 2, s);
    MovingProblem p;
    for (int k = 0; k < 20; ++k) {
      p.t = 0.3 * k;
      p.record = true;
      p.evaluated.clear(), p.values.clear(), p.violations.clear();
      Eigen::VectorXd x = Eigen::VectorXd::Constant(5, 2.0 - 0.1 * k);
      const auto r = solver.solve(p, lower, upper, x);
      p.record = false;
      if (r.status != solvers::SqpStatus::MaxIterations) continue;
      ++checked;
      // The rule, applied by hand to every evaluated point: |c| <= tolerance first, then f, else |c|.
      std::size_t best = 0;
      for (std::size_t i = 1; i < p.evaluated.size(); ++i) {
        const double vi = std::max(p.violations[i], s.tolerance), vb = std::max(p.violations[best], s.tolerance);
        if (vi < vb || (vi == vb && p.values[i] < p.values[best])) best = i;
      }
      EXPECT_EQ(x, p.evaluated[best]) << "max_iterations " << max_iterations << ", k = " << k;
      EXPECT_EQ(r.constraint_violation, p.violations[best]);
      // ... and the equality values handed back are that point's.
      ASSERT_TRUE(solver.constraint_values_valid());
      EXPECT_EQ(solver.constraint_values().lpNorm<Eigen::Infinity>(), p.violations[best]);
      Eigen::VectorXd g(5), c(2);
      Eigen::MatrixXd J(2, 5);
      p.evaluate(x, g, c, J);
      EXPECT_EQ(solver.constraint_values(), c);
    }
  }
  EXPECT_GT(checked, 30);
}

}  // namespace
}  // namespace holotrack
