// holotrack's own SQP with inequalities h(x) >= 0: against closed forms (projection onto a disc and out of one, with an
// equality; the multipliers' signs and values), against NLopt's SLSQP and an independent KKT check on random convex and
// nonconvex instances, and its status when the inequalities, or the equalities with them, cannot be met.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/QR>

#include "holotrack/solvers/nlopt_slsqp.hpp"
#include "holotrack/solvers/sqp.hpp"

namespace holotrack {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// f = 0.5 |x - a|^2,  c = x_2 - z,  h = r^2 - x_0^2 - x_1^2 >= 0 (inside the disc, convex) or its negative
// (outside it, a keep-out zone as around an obstacle: a nonconvex feasible set).
class DiscProblem final : public solvers::SmoothProblem {
 public:
  DiscProblem(Eigen::Vector3d a, double z, double r, bool keep_out)
      : a_(a), z_(z), r_(r), sign_(keep_out ? -1.0 : 1.0) {}
  int variables() const override { return 3; }
  int equalities() const override { return 1; }
  int inequalities() const override { return 1; }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                  Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jac) override {
    grad = x - a_;
    c[0] = x[2] - z_;
    jac << 0.0, 0.0, 1.0;
    return 0.5 * (x - a_).squaredNorm();
  }
  void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> h,
                             Eigen::Ref<Eigen::MatrixXd> jac) override {
    h[0] = sign_ * (r_ * r_ - x[0] * x[0] - x[1] * x[1]);
    jac << -2.0 * sign_ * x[0], -2.0 * sign_ * x[1], 0.0;
  }

 private:
  Eigen::Vector3d a_;
  double z_, r_, sign_;
};

// The closed form: the nearest point of the disc (or of its outside) in the plane x_2 = z; grad f = J' lambda + H' mu
// gives lambda = z - a_2 and, on the circle, x - a = -2 sign mu x, i.e. mu = (|a_01| - r) / (2 r) inside (>= 0 when a
// lies outside) and (r - |a_01|) / (2 r) outside (>= 0 when a lies inside).
TEST(SqpInequalities, DiscProjectionsMatchTheClosedFormWithNonNegativeMultipliers) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(3, -10.0), upper = Eigen::VectorXd::Constant(3, 10.0);
  int active = 0;
  for (const bool keep_out : {false, true}) {
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d a(u(rng), u(rng), u(rng));
      const double r = 1.0, z = 0.5 * u(rng), radius = a.head<2>().norm();
      DiscProblem problem(a, z, r, keep_out);
      Eigen::Vector3d expected(a[0], a[1], z);
      const bool is_active = keep_out ? radius < r : radius > r;
      if (is_active) expected.head<2>() *= r / radius;
      // Start on the feasible side, in the direction of a (the keep-out start outside the disc).
      Eigen::VectorXd x(3);
      x << (keep_out ? 1.5 : 0.2) * a.head<2>() / radius, 0.0;
      solvers::SqpSolver solver(3, 1, {}, 1);
      const solvers::SqpResult result = solver.solve(problem, lower, upper, x);
      SCOPED_TRACE(::testing::Message() << (keep_out ? "keep-out" : "disc") << " a = " << a.transpose());
      ASSERT_EQ(result.status, solvers::SqpStatus::Converged);
      // Converged: the step and the violation below 1e-10; the distance to the optimum is of that order times the
      // conditioning (1 here), so 1e-8 leaves two digits.
      EXPECT_LT((x - expected).lpNorm<Eigen::Infinity>(), 1e-8);
      EXPECT_NEAR(solver.multipliers()[0], z - a[2], 1e-7);
      const double mu = solver.inequality_multipliers()[0];
      EXPECT_GE(mu, 0.0);
      if (is_active) {
        ++active;
        EXPECT_NEAR(mu, keep_out ? (r - radius) / (2.0 * r) : (radius - r) / (2.0 * r), 1e-7);
      } else {
        EXPECT_NEAR(mu, 0.0, 1e-12);
      }
    }
  }
  EXPECT_GT(active, 20);
}

// Random instances in n = 6 with bounds [-2, 2]:
//   f = 0.5 (x - a)' Q (x - a) + g' x  (Q symmetric positive definite),
//   c = e' x - b (convex family) or e' x + 0.3 sin(x_1) + 0.2 x_2^2 - b (nonconvex),
//   h = (r_1^2 - |x - p_1|^2, r_2^2 - |x - p_2|^2) (balls, convex) or with the second one a keep-out ball
//   |x - p_2|^2 - r_2^2 (nonconvex).
class RandomProblem final : public solvers::SmoothProblem {
 public:
  RandomProblem(std::mt19937& rng, bool nonconvex) : nonconvex_(nonconvex) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::MatrixXd M(6, 6);
    for (int i = 0; i < 36; ++i) M.data()[i] = u(rng);
    Q_ = M * M.transpose() + 0.5 * Eigen::MatrixXd::Identity(6, 6);
    a_ = Eigen::VectorXd::NullaryExpr(6, [&] { return 1.5 * u(rng); });
    g_ = Eigen::VectorXd::NullaryExpr(6, [&] { return 0.3 * u(rng); });
    e_ = Eigen::VectorXd::NullaryExpr(6, [&] { return u(rng); });
    b_ = 0.3 * u(rng);
    p1_ = Eigen::VectorXd::NullaryExpr(6, [&] { return 0.3 * u(rng); });
    // Convex: a second ball overlapping the first (the instance stays feasible); nonconvex: a keep-out ball near it.
    p2_ = nonconvex ? Eigen::VectorXd::NullaryExpr(6, [&] { return 0.8 * u(rng); }).eval()
                    : (p1_ + Eigen::VectorXd::NullaryExpr(6, [&] { return 0.2 * u(rng); })).eval();
    r1_ = 1.2, r2_ = nonconvex ? 0.5 : 1.0;
  }
  int variables() const override { return 6; }
  int equalities() const override { return 1; }
  int inequalities() const override { return 2; }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                  Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jac) override {
    const Eigen::VectorXd dx = x - a_;
    grad = Q_ * dx + g_;
    c[0] = e_.dot(x) - b_;
    jac.row(0) = e_.transpose();
    if (nonconvex_) {
      c[0] += 0.3 * std::sin(x[1]) + 0.2 * x[2] * x[2];
      jac(0, 1) += 0.3 * std::cos(x[1]);
      jac(0, 2) += 0.4 * x[2];
    }
    return 0.5 * dx.dot(Q_ * dx) + g_.dot(x);
  }
  void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> h,
                             Eigen::Ref<Eigen::MatrixXd> jac) override {
    h[0] = r1_ * r1_ - (x - p1_).squaredNorm();
    jac.row(0) = -2.0 * (x - p1_).transpose();
    const double s = nonconvex_ ? -1.0 : 1.0;
    h[1] = s * (r2_ * r2_ - (x - p2_).squaredNorm());
    jac.row(1) = -2.0 * s * (x - p2_).transpose();
  }

 private:
  bool nonconvex_;
  Eigen::MatrixXd Q_;
  Eigen::VectorXd a_, g_, e_, p1_, p2_;
  double b_, r1_, r2_;
};

// An independent KKT check at x: multipliers by least squares on the active rows (h < 1e-8) and bounds (within
// 1e-9), then max(stationarity, violation, -min multiplier of the inequalities and bounds, with the bound's side).
double kkt_residual(solvers::SmoothProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                    const Eigen::VectorXd& x) {
  const int n = p.variables(), m = p.equalities(), q = p.inequalities();
  Eigen::VectorXd g(n), c(m), h(q);
  Eigen::MatrixXd J(m, n), H(q, n);
  p.evaluate(x, g, c, J);
  p.evaluate_inequalities(x, h, H);
  std::vector<Eigen::VectorXd> normals;
  std::vector<int> sign;  // 0 equality, +1 a multiplier that must be >= 0, -1 <= 0
  for (int i = 0; i < m; ++i) normals.push_back(J.row(i).transpose()), sign.push_back(0);
  for (int i = 0; i < q; ++i)
    if (h[i] < 1e-8) normals.push_back(H.row(i).transpose()), sign.push_back(1);
  for (int j = 0; j < n; ++j) {
    if (x[j] <= lower[j] + 1e-9) normals.push_back(Eigen::VectorXd::Unit(n, j)), sign.push_back(1);
    if (x[j] >= upper[j] - 1e-9) normals.push_back(Eigen::VectorXd::Unit(n, j)), sign.push_back(-1);
  }
  Eigen::MatrixXd N(n, static_cast<int>(normals.size()));
  for (std::size_t k = 0; k < normals.size(); ++k) N.col(static_cast<int>(k)) = normals[k];
  const Eigen::VectorXd y = N.colPivHouseholderQr().solve(g);
  double r = std::max((N * y - g).lpNorm<Eigen::Infinity>(), c.lpNorm<Eigen::Infinity>());
  if (q > 0) r = std::max(r, -h.minCoeff());
  for (std::size_t k = 0; k < sign.size(); ++k) r = std::max(r, -sign[k] * y[static_cast<int>(k)]);
  return r;
}

TEST(SqpInequalities, RandomInstancesReachNloptSlsqpsOptimum) {
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(6, -2.0), upper = Eigen::VectorXd::Constant(6, 2.0);
  for (const bool nonconvex : {false, true}) {
    std::mt19937 rng(nonconvex ? 29 : 17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int both = 0, agree = 0, active = 0;
    double worst = 0.0, worst_kkt = 0.0, worst_kkt_ref = 0.0;
    const int instances = 200;
    for (int k = 0; k < instances; ++k) {
      RandomProblem problem(rng, nonconvex);
      const Eigen::VectorXd start = Eigen::VectorXd::NullaryExpr(6, [&] { return 0.5 * u(rng); });
      Eigen::VectorXd x_own = start, x_ref = start;
      solvers::SqpSolver own(6, 1, {}, 2);
      solvers::NloptSlsqp reference(6, 1, 1e-12, 5000, 2);
      const solvers::SqpResult r_own = own.solve(problem, lower, upper, x_own);
      const solvers::SqpResult r_ref = reference.solve(problem, lower, upper, x_ref);
      // NLopt's own test is |c|, max(-h) <= its tolerance 1e-12, which it misses by a little now and then: 1e-10
      // counts.
      const bool ref_ok = r_ref.status == solvers::SqpStatus::Converged ||
                          (r_ref.status == solvers::SqpStatus::Infeasible && r_ref.constraint_violation <= 1e-10);
      if (r_own.status != solvers::SqpStatus::Converged || !ref_ok) continue;
      const double kkt_own = kkt_residual(problem, lower, upper, x_own),
                   kkt_ref = kkt_residual(problem, lower, upper, x_ref);
      worst_kkt = std::max(worst_kkt, kkt_own);
      worst_kkt_ref = std::max(worst_kkt_ref, kkt_ref);
      ++both;
      if ((own.inequality_multipliers().array() > 1e-8).any()) ++active;
      EXPECT_GE(own.inequality_multipliers().minCoeff(), -1e-9);  // mu >= 0 at a converged point
      const double gap = (x_own - x_ref).lpNorm<Eigen::Infinity>();
      // The own result is a KKT point to 1e-6 (checked above, independently); NLopt's to ~1e-6 too (measured 1.2e-6,
      // its x tolerance is relative), so where they find the same optimum they agree to 1.5e-7 (measured), and 1e-6
      // separates that from a different local optimum (those differ by O(0.1)).
      if (gap < 1e-6) ++agree, worst = std::max(worst, gap);
    }
    std::printf(
        "[ measured ] %s: both converged %d / %d, same optimum %d (max gap %.2g), an inequality active in %d, "
        "max KKT residual own %.2g nlopt %.2g\n",
        nonconvex ? "nonconvex" : "convex", both, instances, agree, worst, active, worst_kkt, worst_kkt_ref);
    // The stopping test ends at a QP step |d|_inf <= 1e3 tolerance = 1e-7 (sqp.hpp), where the Lagrangian's gradient is
    // |B d| <= |B| 1e-7: below 1e-6 for these instances' curvatures (measured up to 7.6e-7).
    EXPECT_LT(worst_kkt, 1e-6);
    EXPECT_GE(both, instances * 9 / 10);
    EXPECT_GT(active, both / 4);  // the inequalities do matter
    if (!nonconvex) {
      EXPECT_EQ(agree, both);  // one optimum: both must find it
    } else {
      EXPECT_GE(agree, both * 9 / 10);  // from the same start, a different local optimum only now and then
    }
  }
}

// h = 1 - |x|^2 >= 0 with x_0 in [2, 3]: no point meets it; the result is the one violating it least, (2, 0), h = -3.
TEST(SqpInequalities, InfeasibleInequalitiesReturnTheLeastViolatingPoint) {
  class Problem final : public solvers::SmoothProblem {
   public:
    int variables() const override { return 2; }
    int equalities() const override { return 0; }
    int inequalities() const override { return 1; }
    double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                    Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::MatrixXd>) override {
      grad = x;
      grad[1] -= 0.5;  // f = 0.5 |x|^2 - 0.5 x_1: pulls x_1 off the least-violating line
      return 0.5 * x.squaredNorm() - 0.5 * x[1];
    }
    void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> h,
                               Eigen::Ref<Eigen::MatrixXd> jac) override {
      h[0] = 1.0 - x.squaredNorm();
      jac.row(0) = -2.0 * x.transpose();
    }
  } problem;
  Eigen::VectorXd lower(2), upper(2), x(2);
  lower << 2.0, -1.0;
  upper << 3.0, 1.0;
  x << 2.5, 0.7;
  solvers::SqpSolver solver(2, 0, {}, 1);
  const solvers::SqpResult result = solver.solve(problem, lower, upper, x);
  EXPECT_EQ(result.status, solvers::SqpStatus::Infeasible);
  EXPECT_TRUE(result.elastic);
  // The violation 4 + x_1^2 - 1 is pulled with weight 1e3 rho = 1e9 against f's 0.5 x_1: x_1 ~ 0.25e-9.
  EXPECT_NEAR(x[0], 2.0, 1e-12);
  EXPECT_NEAR(x[1], 0.0, 1e-6);
  EXPECT_NEAR(result.constraint_violation, 3.0, 1e-6);
}

// c = x_0 - 3 = 0 and h = 1 - |x|^2 >= 0 cannot both hold: the inequality is kept, the equality met as closely as it
// allows, at (1, 0) with |c| = 2.
TEST(SqpInequalities, EqualitiesInConflictWithTheInequalitiesAreRelaxedFirst) {
  class Problem final : public solvers::SmoothProblem {
   public:
    int variables() const override { return 2; }
    int equalities() const override { return 1; }
    int inequalities() const override { return 1; }
    double evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad,
                    Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jac) override {
      grad = 0.1 * x;
      c[0] = x[0] - 3.0;
      jac << 1.0, 0.0;
      return 0.05 * x.squaredNorm();
    }
    void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> h,
                               Eigen::Ref<Eigen::MatrixXd> jac) override {
      h[0] = 1.0 - x.squaredNorm();
      jac.row(0) = -2.0 * x.transpose();
    }
  } problem;
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(2, -5.0), upper = Eigen::VectorXd::Constant(2, 5.0);
  Eigen::VectorXd x(2);
  x << 0.1, 0.5;
  solvers::SqpSolver solver(2, 1, {}, 1);
  const solvers::SqpResult result = solver.solve(problem, lower, upper, x);
  EXPECT_EQ(result.status, solvers::SqpStatus::Infeasible);
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 0.0, 1e-6);
  EXPECT_GE(1.0 - x.squaredNorm(), -1e-10);  // the inequality held to the solver's tolerance
  EXPECT_NEAR(result.constraint_violation, 2.0, 1e-6);
}

TEST(SqpInequalities, AProblemWithAnotherInequalityCountFails) {
  DiscProblem problem(Eigen::Vector3d(2.0, 0.0, 0.0), 0.0, 1.0, false);
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(3, -10.0), upper = Eigen::VectorXd::Constant(3, 10.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  solvers::SqpSolver two(3, 1, {}, 2);
  EXPECT_EQ(two.solve(problem, lower, upper, x).status, solvers::SqpStatus::Failed);
  // A solver sized without inequalities does not silently drop the problem's either.
  solvers::SqpSolver none(3, 1);
  EXPECT_EQ(none.solve(problem, lower, upper, x).status, solvers::SqpStatus::Failed);
  EXPECT_EQ(x, Eigen::VectorXd::Zero(3));  // untouched
}

}  // namespace
}  // namespace holotrack
