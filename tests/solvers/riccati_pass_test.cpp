// bench/support/riccati_pass.hpp, the stagewise pass behind docs/performance.md's "A stagewise QP at these sizes":
// its inputs minimise the LQ problem's cost. Checked against the cost itself, written here from the problem's
// definition (the dynamics rolled out from x_0, every stage's terms summed): since the cost is quadratic in the inputs,
// central differences of it are exact up to rounding, and its gradient must vanish at the minimiser. And against the
// benchmark's own dense KKT solve, a second algorithm on the same instance.
#include <gtest/gtest.h>

#include <algorithm>

#include "support/riccati_pass.hpp"

namespace holotrack::bench {
namespace {

// sum_k<N (0.5 x'Q x + u'S x + 0.5 u'R u + q'x + r'u) + 0.5 x_N'Q_N x_N + q_N'x_N, with theta_k+1 = theta_k + T u_k
// and the state's second half the last input.
double lq_cost(const StagewiseLq& lq, const Eigen::VectorXd& inputs) {
  StateVector x = lq.x0;
  double cost = 0.0;
  for (int k = 0; k < lq.stages(); ++k) {
    const InputVector u = inputs.segment<7>(7 * k);
    cost += 0.5 * x.dot(lq.Q[k] * x) + u.dot(lq.S[k] * x) + 0.5 * u.dot(lq.R[k] * u) + lq.q[k].dot(x) + lq.r[k].dot(u);
    x.head<7>() += lq.period_s * u;
    x.tail<7>() = u;
  }
  const int N = lq.stages();
  return cost + 0.5 * x.dot(lq.Q[N] * x) + lq.q[N].dot(x);
}

Eigen::VectorXd cost_gradient(const StagewiseLq& lq, const Eigen::VectorXd& inputs) {
  constexpr double step = 1e-3;  // exact for a quadratic but for rounding, ~1e-16 |cost| / step
  Eigen::VectorXd grad(inputs.size()), x = inputs;
  for (Eigen::Index i = 0; i < inputs.size(); ++i) {
    x[i] = inputs[i] + step;
    const double plus = lq_cost(lq, x);
    x[i] = inputs[i] - step;
    grad[i] = (plus - lq_cost(lq, x)) / (2.0 * step);
    x[i] = inputs[i];
  }
  return grad;
}

TEST(RiccatiPass, InputsMinimiseTheStagewiseCost) {
  for (const int stages : {1, 2, 10, 20}) {
    for (const unsigned seed : {1u, 2u, 3u}) {
      const StagewiseLq lq = random_stagewise_lq(stages, seed);
      RiccatiPass pass(stages);
      Eigen::VectorXd inputs(7 * stages);
      pass.solve(lq, inputs);
      // The gradient at the pass's inputs against its size at zero inputs: the rounding of the differences is
      // ~1e-16 x |cost| / 1e-3 (|cost| ~ 1e2 here), some 1e-11 against a gradient of order 1-10.
      const double at_zero = cost_gradient(lq, Eigen::VectorXd::Zero(7 * stages)).lpNorm<Eigen::Infinity>();
      EXPECT_LT(cost_gradient(lq, inputs).lpNorm<Eigen::Infinity>(), 1e-8 * at_zero)
          << stages << " stages, seed " << seed;
      // No other input vector is cheaper (the cost is convex): a few random perturbations.
      const double best = lq_cost(lq, inputs);
      for (int trial = 0; trial < 5; ++trial)
        EXPECT_GT(lq_cost(lq, inputs + 1e-3 * Eigen::VectorXd::Random(7 * stages)), best);
      // The dense KKT solve agrees: both are backward stable on these well-conditioned instances.
      const Eigen::VectorXd dense = dense_kkt_inputs(lq);
      EXPECT_LT((inputs - dense).lpNorm<Eigen::Infinity>(), 1e-10 * std::max(1.0, dense.lpNorm<Eigen::Infinity>()))
          << stages << " stages, seed " << seed;
    }
  }
}

}  // namespace
}  // namespace holotrack::bench
