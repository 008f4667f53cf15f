// DenseQp against independent references: KKT conditions evaluated here, brute-force
// enumeration of active sets, NLopt's SLSQP, closed-form solutions and hand-made cases.
#include "holotrack/solvers/dense_qp.hpp"

#include <gtest/gtest.h>
#include <nlopt.h>

#include <Eigen/Dense>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

namespace {

namespace hs = holotrack::solvers;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using hs::ActiveSide;
using hs::QpStatus;

constexpr double kInf = std::numeric_limits<double>::infinity();

// HOLOTRACK_TEST_SCALE multiplies the number of random problems (default 1).
int test_scale() {
  const char* text = std::getenv("HOLOTRACK_TEST_SCALE");
  return text ? std::max(1, std::atoi(text)) : 1;
}

struct Qp {
  MatrixXd H;
  VectorXd g;
  MatrixXd Ae;
  VectorXd be;
  MatrixXd Ai;
  VectorXd cl, cu, xl, xu;
  VectorXd x_feasible;  // a point satisfying every constraint, known by construction

  int n() const { return int(H.rows()); }
  double objective(const VectorXd& x) const { return 0.5 * x.dot(H * x) + g.dot(x); }
};

Qp unconstrained(const MatrixXd& H, const VectorXd& g) {
  const int n = int(H.rows());
  return {H,           g,           MatrixXd(0, n), VectorXd(0), MatrixXd(0, n),
          VectorXd(0), VectorXd(0), VectorXd(0),    VectorXd(0), VectorXd::Zero(n)};
}

struct Result {
  hs::QpInfo info;
  VectorXd x, lambda_eq, lambda_in, lambda_b;
  std::vector<ActiveSide> rows, bounds;
};

Result run(hs::DenseQp& solver, const Qp& qp) {
  Result r;
  r.x = VectorXd::Constant(qp.n(), 12345.0);
  r.info = solver.solve(qp.H, qp.g, qp.Ae, qp.be, qp.Ai, qp.cl, qp.cu, qp.xl, qp.xu, r.x);
  r.lambda_eq = solver.equality_multipliers();
  r.lambda_in = solver.row_multipliers();
  r.lambda_b = solver.bound_multipliers();
  r.rows.assign(solver.row_active_set().begin(), solver.row_active_set().end());
  r.bounds.assign(solver.bound_active_set().begin(), solver.bound_active_set().end());
  return r;
}

Result run(const Qp& qp, const hs::DenseQpSettings& settings = {}) {
  hs::DenseQp solver(qp.n(), int(qp.Ae.rows()), int(qp.Ai.rows()), settings);
  return run(solver, qp);
}

class Random {
 public:
  explicit Random(unsigned seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  MatrixXd gaussian(int rows, int cols) {
    std::normal_distribution<double> normal;
    MatrixXd m(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) m(i, j) = normal(rng_);
    return m;
  }
  VectorXd uniform_vector(int n, double lo, double hi) {
    VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = uniform(lo, hi);
    return v;
  }
  // Well-conditioned SPD matrix: eigenvalues roughly in [0.1, 4].
  MatrixXd spd(int n) {
    const MatrixXd m = gaussian(n, n);
    return m * m.transpose() / n + 0.1 * MatrixXd::Identity(n, n);
  }

  // SPD matrix with eigenvalues log-uniform in [10^-decades, 1].
  MatrixXd ill_conditioned(int n, double decades) {
    const MatrixXd q = gaussian(n, n).householderQr().householderQ();
    VectorXd eigenvalues(n);
    for (int i = 0; i < n; ++i) eigenvalues[i] = std::pow(10.0, -uniform(0.0, decades));
    return q * eigenvalues.asDiagonal() * q.transpose();
  }

  // Random QP built around a known feasible point x0 (so it is feasible), with rows of unit-ish
  // norm of every kind: two-sided, one-sided, equal sides (cl = cu) and free (both infinite).
  // The unconstrained minimiser is x0 + pull N(0, I): the larger pull, the more constraints bind.
  Qp problem(int n, int m_eq, int m_in, bool bounds, double pull = 2.0) {
    Qp qp;
    qp.x_feasible = uniform_vector(n, -1.0, 1.0);
    const VectorXd& x0 = qp.x_feasible;
    qp.H = spd(n);
    qp.g = -qp.H * (x0 + pull * gaussian(n, 1));
    qp.Ae = gaussian(m_eq, n);
    qp.be = qp.Ae * x0;
    qp.Ai = gaussian(m_in, n) / std::sqrt(double(n));
    const VectorXd ax0 = qp.Ai * x0;
    qp.cl.resize(m_in);
    qp.cu.resize(m_in);
    for (int i = 0; i < m_in; ++i) {
      const int kind = integer(0, 9);
      qp.cl[i] = kind <= 5 ? ax0[i] - uniform(0.0, 0.5) : -kInf;  // 0-3 two-sided, 4-5 lower only
      qp.cu[i] = kind <= 3 || kind == 6 || kind == 7 ? ax0[i] + uniform(0.0, 0.5) : kInf;  // 6-7 upper only
      if (kind == 8) qp.cl[i] = qp.cu[i] = ax0[i];                                         // 8 equal sides
    }                                                                                      // 9 free
    if (bounds) {
      qp.xl.resize(n);
      qp.xu.resize(n);
      for (int j = 0; j < n; ++j) {
        qp.xl[j] = chance(0.2) ? -kInf : x0[j] - uniform(0.0, 1.0);
        qp.xu[j] = chance(0.2) ? kInf : x0[j] + uniform(0.0, 1.0);
      }
    }
    return qp;
  }

 private:
  std::mt19937 rng_;
};

// KKT conditions of the QP at (x, multipliers), evaluated from the problem data alone.
struct Kkt {
  double primal = 0.0;           // max constraint violation
  double stationarity = 0.0;     // |H x + g - Ae' l_eq - Ai' l_in - l_b|_inf / (1 + |g|_inf + |Hx|_inf)
  double sign = 0.0;             // largest multiplier pushing against a side that does not exist
  double complementarity = 0.0;  // max |multiplier * residual of its side|
};

Kkt kkt(const Qp& qp, const Result& r) {
  const VectorXd& x = r.x;
  Kkt k;
  if (qp.Ae.rows() > 0) k.primal = (qp.Ae * x - qp.be).cwiseAbs().maxCoeff();
  auto side = [&k](double value, double lo, double hi, double lambda) {
    k.primal = std::max({k.primal, lo - value, value - hi});
    // lambda > 0 belongs to the lower side, lambda < 0 to the upper side (header convention).
    const double at_lower = std::max(lambda, 0.0), at_upper = std::max(-lambda, 0.0);
    if (at_lower > 0.0) {
      if (lo == -kInf)
        k.sign = std::max(k.sign, at_lower);
      else
        k.complementarity = std::max(k.complementarity, at_lower * std::abs(value - lo));
    }
    if (at_upper > 0.0) {
      if (hi == kInf)
        k.sign = std::max(k.sign, at_upper);
      else
        k.complementarity = std::max(k.complementarity, at_upper * std::abs(hi - value));
    }
  };
  const VectorXd ax = qp.Ai * x;
  for (int i = 0; i < qp.Ai.rows(); ++i) side(ax[i], qp.cl[i], qp.cu[i], r.lambda_in[i]);
  for (int j = 0; j < qp.n(); ++j)
    if (qp.xl.size() > 0)
      side(x[j], qp.xl[j], qp.xu[j], r.lambda_b[j]);
    else
      side(x[j], -kInf, kInf, r.lambda_b[j]);
  const VectorXd hx = qp.H * x;
  const VectorXd residual = hx + qp.g - qp.Ae.transpose() * r.lambda_eq - qp.Ai.transpose() * r.lambda_in - r.lambda_b;
  k.stationarity =
      residual.lpNorm<Eigen::Infinity>() / (1.0 + qp.g.lpNorm<Eigen::Infinity>() + hx.lpNorm<Eigen::Infinity>());
  return k;
}

// Tolerances of the KKT checks. The solver accepts residuals of 1e-9 * max(1, |row|) and the
// generated rows have norm about 1 (bounds exactly 1), so a 1e-8 bound on the violation leaves
// a factor 10. The multipliers are exact on the active set up to rounding (~1e-13 here), so
// stationarity and complementarity also get 1e-8.
constexpr double kKktTolerance = 1e-8;

void expect_kkt(const Qp& qp, const Result& r) {
  ASSERT_EQ(r.info.status, QpStatus::Solved);
  const Kkt k = kkt(qp, r);
  EXPECT_LE(k.primal, kKktTolerance);
  EXPECT_LE(k.stationarity, kKktTolerance);
  EXPECT_LE(k.sign, kKktTolerance);
  EXPECT_LE(k.complementarity, kKktTolerance);
  // The reported numbers describe the returned x (residuals are recomputed the same way here).
  EXPECT_NEAR(r.info.primal_residual, k.primal, 1e-12);
  EXPECT_NEAR(r.info.objective, qp.objective(r.x), 1e-10 * (1.0 + std::abs(r.info.objective)));
  // The reported active set agrees with the multipliers and with the residuals.
  const VectorXd ax = qp.Ai * r.x;
  for (int i = 0; i < qp.Ai.rows(); ++i) {
    if (r.rows[i] == ActiveSide::Lower) {
      EXPECT_NEAR(ax[i], qp.cl[i], kKktTolerance);
    }
    if (r.rows[i] == ActiveSide::Upper) {
      EXPECT_NEAR(ax[i], qp.cu[i], kKktTolerance);
    }
    if (r.rows[i] == ActiveSide::Inactive) {
      EXPECT_EQ(r.lambda_in[i], 0.0);
    }
  }
  for (int j = 0; j < qp.xl.size(); ++j) {
    if (r.bounds[j] == ActiveSide::Lower) {
      EXPECT_NEAR(r.x[j], qp.xl[j], kKktTolerance);
    }
    if (r.bounds[j] == ActiveSide::Upper) {
      EXPECT_NEAR(r.x[j], qp.xu[j], kKktTolerance);
    }
    if (r.bounds[j] == ActiveSide::Inactive) {
      EXPECT_EQ(r.lambda_b[j], 0.0);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 1. Random strictly convex problems satisfy the KKT conditions.

TEST(DenseQpKkt, RandomProblems) {
  Random random(20240611);
  const int count = 2000 * test_scale();
  int active_total = 0;
  for (int trial = 0; trial < count; ++trial) {
    const int n = random.integer(2, 30);
    const Qp qp = random.problem(n, random.integer(0, n - 1), random.integer(0, 2 * n), random.chance(0.8),
                                 random.uniform(0.05, 3.0));
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Result r = run(qp);
    expect_kkt(qp, r);
    active_total += r.info.active_count - int(qp.Ae.rows());
  }
  EXPECT_GT(active_total, count);  // the problems exercise inequality constraints
}

// Condition numbers up to 1e6: the same KKT tolerances still hold (errors grow like cond * eps).
TEST(DenseQpKkt, IllConditionedHessians) {
  Random random(31);
  const int count = 200 * test_scale();
  for (int trial = 0; trial < count; ++trial) {
    const int n = random.integer(2, 30);
    Qp qp = random.problem(n, random.integer(0, n / 2), random.integer(0, 2 * n), true);
    qp.H = random.ill_conditioned(n, 6.0);
    qp.g = -qp.H * (qp.x_feasible + 2.0 * random.gaussian(n, 1));
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_kkt(qp, run(qp));
  }
}

TEST(DenseQpKkt, LargestSizes) {
  Random random(7);
  const Qp qp = random.problem(300, 100, 300, true);
  expect_kkt(qp, run(qp));
}

// ---------------------------------------------------------------------------------------------
// 2. Brute force: the optimum is the best feasible minimiser over all faces (subsets of sides
// held as equalities with a non-singular KKT matrix).

struct Side {
  VectorXd normal;  // normal' x >= rhs
  double rhs;
};

std::vector<Side> inequality_sides(const Qp& qp) {
  std::vector<Side> sides;
  for (int i = 0; i < qp.Ai.rows(); ++i) {
    if (qp.cl[i] > -kInf) sides.push_back({qp.Ai.row(i).transpose(), qp.cl[i]});
    if (qp.cu[i] < kInf) sides.push_back({-qp.Ai.row(i).transpose(), -qp.cu[i]});
  }
  for (int j = 0; j < qp.xl.size(); ++j) {
    if (qp.xl[j] > -kInf) sides.push_back({VectorXd::Unit(qp.n(), j), qp.xl[j]});
    if (qp.xu[j] < kInf) sides.push_back({-VectorXd::Unit(qp.n(), j), -qp.xu[j]});
  }
  return sides;
}

VectorXd brute_force(const Qp& qp) {
  const int n = qp.n(), m_eq = int(qp.Ae.rows());
  const std::vector<Side> sides = inequality_sides(qp);
  double best = kInf;
  VectorXd best_x;
  for (unsigned mask = 0; mask < (1u << sides.size()); ++mask) {
    const int m = m_eq + std::popcount(mask);
    if (m > n) continue;
    MatrixXd A(m, n);
    VectorXd b(m);
    A.topRows(m_eq) = qp.Ae;
    b.head(m_eq) = qp.be;
    for (int s = 0, row = m_eq; s < int(sides.size()); ++s)
      if (mask & (1u << s)) {
        A.row(row) = sides[s].normal.transpose();
        b[row++] = sides[s].rhs;
      }
    MatrixXd kkt_matrix = MatrixXd::Zero(n + m, n + m);
    kkt_matrix << qp.H, A.transpose(), A, MatrixXd::Zero(m, m);
    VectorXd rhs(n + m);
    rhs << -qp.g, b;
    const Eigen::FullPivLU<MatrixXd> lu(kkt_matrix);
    if (lu.rank() < n + m) continue;
    const VectorXd x = lu.solve(rhs).head(n);
    bool feasible = true;
    for (const Side& side : sides) feasible = feasible && side.normal.dot(x) >= side.rhs - 1e-9;
    if (feasible && qp.objective(x) < best) {
      best = qp.objective(x);
      best_x = x;
    }
  }
  return best_x;
}

TEST(DenseQpOracle, BruteForceEnumeration) {
  Random random(99);
  const int count = 1000 * test_scale();
  for (int trial = 0; trial < count; ++trial) {
    const int n = random.integer(1, 5);
    Qp qp = random.problem(n, random.integer(0, n - 1), random.integer(0, 4), random.chance(0.7));
    if (inequality_sides(qp).size() > 10) continue;  // keeps 2^sides enumerations small
    SCOPED_TRACE("trial " + std::to_string(trial));
    const VectorXd expected = brute_force(qp);
    const Result r = run(qp);
    ASSERT_EQ(r.info.status, QpStatus::Solved);
    // Both sides are exact up to rounding of well-conditioned 5x5 systems (~1e-14).
    EXPECT_LE((r.x - expected).lpNorm<Eigen::Infinity>(), 1e-8);
    EXPECT_NEAR(r.info.objective, qp.objective(expected), 1e-8 * (1.0 + std::abs(r.info.objective)));
  }
}

// ---------------------------------------------------------------------------------------------
// 3. NLopt's SLSQP (an independent SQP code) on the same problems.

struct NloptRows {
  const Qp* qp;
  MatrixXd normals;  // inequality rows as normal' x >= rhs (bounds go to NLopt's bounds)
  VectorXd rhs;
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  const Qp& qp = *static_cast<const NloptRows*>(data)->qp;
  const Eigen::Map<const VectorXd> xv(x, n);
  const VectorXd hx = qp.H * xv;
  if (grad) VectorXd::Map(grad, n) = hx + qp.g;
  return 0.5 * xv.dot(hx) + qp.g.dot(xv);
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void nlopt_equalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const Qp& qp = *static_cast<const NloptRows*>(data)->qp;
  VectorXd::Map(result, m) = qp.Ae * Eigen::Map<const VectorXd>(x, n) - qp.be;
  if (grad) Eigen::Map<RowMajor>(grad, m, n) = qp.Ae;
}

void nlopt_inequalities(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto* rows = static_cast<const NloptRows*>(data);
  VectorXd::Map(result, m) = rows->rhs - rows->normals * Eigen::Map<const VectorXd>(x, n);  // <= 0
  if (grad) Eigen::Map<RowMajor>(grad, m, n) = -rows->normals;
}

VectorXd solve_with_nlopt(const Qp& qp, nlopt_result& status) {
  const int n = qp.n(), m_eq = int(qp.Ae.rows());
  NloptRows rows{&qp, MatrixXd(0, n), VectorXd(0)};
  Qp rows_only = qp;
  rows_only.xl.resize(0);
  rows_only.xu.resize(0);
  const std::vector<Side> sides = inequality_sides(rows_only);
  rows.normals.resize(int(sides.size()), n);
  rows.rhs.resize(int(sides.size()));
  for (int s = 0; s < int(sides.size()); ++s) {
    rows.normals.row(s) = sides[s].normal.transpose();
    rows.rhs[s] = sides[s].rhs;
  }
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  nlopt_set_min_objective(opt, nlopt_objective, &rows);
  const std::vector<double> eq_tol(m_eq, 1e-12), in_tol(sides.size(), 1e-12);
  if (m_eq > 0) nlopt_add_equality_mconstraint(opt, m_eq, nlopt_equalities, &rows, eq_tol.data());
  if (!sides.empty())
    nlopt_add_inequality_mconstraint(opt, unsigned(sides.size()), nlopt_inequalities, &rows, in_tol.data());
  if (qp.xl.size() > 0) {
    nlopt_set_lower_bounds(opt, qp.xl.data());
    nlopt_set_upper_bounds(opt, qp.xu.data());
  }
  nlopt_set_xtol_rel(opt, 1e-12);
  nlopt_set_ftol_rel(opt, 1e-15);
  nlopt_set_maxeval(opt, 5000);
  VectorXd x = qp.x_feasible;
  double f = 0.0;
  status = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  return x;
}

TEST(DenseQpOracle, AgreesWithNloptSlsqp) {
  Random random(4242);
  const int count = 100 * test_scale();
  for (int trial = 0; trial < count; ++trial) {
    const int n = random.integer(2, 12);
    const Qp qp = random.problem(n, random.integer(0, std::min(3, n - 1)), random.integer(0, 10), true);
    SCOPED_TRACE("trial " + std::to_string(trial));
    nlopt_result status{};
    const VectorXd reference = solve_with_nlopt(qp, status);
    ASSERT_GT(status, 0) << "NLopt failed with code " << status;
    const Result r = run(qp);
    ASSERT_EQ(r.info.status, QpStatus::Solved);
    // SLSQP stops on relative step (1e-12) or objective change (1e-15); its own final QP
    // subproblem is solved to about 1e-10, and near-degenerate problems slow its convergence.
    // 1e-5 bounds the distance SLSQP may still be from the optimum when it stops.
    EXPECT_LE((r.x - reference).lpNorm<Eigen::Infinity>(), 1e-5);
  }
}

// ---------------------------------------------------------------------------------------------
// 4. Closed forms, hand-made cases, infeasible, non-convex, invalid and degenerate problems.

TEST(DenseQpCases, UnconstrainedIsNewtonStep) {
  Random random(1);
  for (int n : {1, 2, 7, 30}) {
    const Qp qp = unconstrained(random.spd(n), random.gaussian(n, 1));
    const Result r = run(qp);
    ASSERT_EQ(r.info.status, QpStatus::Solved);
    // x = -H^-1 g by Householder QR (not Cholesky); the eigenvalues >= 0.1 keep errors ~1e-14.
    const VectorXd expected = -qp.H.colPivHouseholderQr().solve(qp.g);
    EXPECT_LE((r.x - expected).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_EQ(r.info.iterations, 0);
    EXPECT_EQ(r.info.active_count, 0);
  }
}

TEST(DenseQpCases, EqualityOnlyIsKktSolve) {
  Random random(2);
  for (int n : {2, 7, 20}) {
    const int m = n / 2;
    Qp qp = unconstrained(random.spd(n), random.gaussian(n, 1));
    qp.Ae = random.gaussian(m, n);
    qp.be = random.gaussian(m, 1);
    // [H -Ae'; Ae 0] [x; lambda] = [-g; be] encodes H x + g = Ae' lambda (header convention).
    MatrixXd k(n + m, n + m);
    k << qp.H, -qp.Ae.transpose(), qp.Ae, MatrixXd::Zero(m, m);
    VectorXd rhs(n + m);
    rhs << -qp.g, qp.be;
    const VectorXd expected = k.fullPivLu().solve(rhs);
    const Result r = run(qp);
    ASSERT_EQ(r.info.status, QpStatus::Solved);
    EXPECT_LE((r.x - expected.head(n)).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LE((r.lambda_eq - expected.tail(m)).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_LE(r.info.dual_residual, 1e-10);
  }
}

// 1-D problems whose answer is known by hand; they pin the multiplier sign convention.
TEST(DenseQpCases, HandSolvedSignConvention) {
  const MatrixXd H = MatrixXd::Constant(1, 1, 1.0);
  Qp qp = unconstrained(H, VectorXd::Constant(1, -3.0));  // min 0.5 x^2 - 3x, free optimum x = 3
  qp.xl = VectorXd::Constant(1, -kInf);
  qp.xu = VectorXd::Constant(1, 1.0);  // x <= 1 binds: x = 1, x + g = -2 = lambda_b
  Result r = run(qp);
  ASSERT_EQ(r.info.status, QpStatus::Solved);
  EXPECT_DOUBLE_EQ(r.x[0], 1.0);
  EXPECT_DOUBLE_EQ(r.lambda_b[0], -2.0);
  EXPECT_EQ(r.bounds[0], ActiveSide::Upper);
  EXPECT_DOUBLE_EQ(r.info.objective, -2.5);

  // Row 2x >= 4 with g = -1 (free optimum 1): x = 2 and x + g = 1 = 2 lambda_in, lambda_in > 0
  // at a lower side.
  qp.g[0] = -1.0;
  qp.xl.resize(0);
  qp.xu.resize(0);
  qp.Ai = MatrixXd::Constant(1, 1, 2.0);
  qp.cl = VectorXd::Constant(1, 4.0);
  qp.cu = VectorXd::Constant(1, kInf);
  r = run(qp);
  ASSERT_EQ(r.info.status, QpStatus::Solved);
  EXPECT_DOUBLE_EQ(r.x[0], 2.0);
  EXPECT_DOUBLE_EQ(r.lambda_in[0], 0.5);
  EXPECT_EQ(r.rows[0], ActiveSide::Lower);
}

TEST(DenseQpCases, InfeasibleProblems) {
  const MatrixXd H = MatrixXd::Identity(2, 2);
  // x1 + x2 = 10 with 0 <= x <= 1.
  Qp qp = unconstrained(H, VectorXd::Zero(2));
  qp.Ae = MatrixXd::Ones(1, 2);
  qp.be = VectorXd::Constant(1, 10.0);
  qp.xl = VectorXd::Zero(2);
  qp.xu = VectorXd::Ones(2);
  EXPECT_EQ(run(qp).info.status, QpStatus::Infeasible);

  // Inconsistent rows: x1 + x2 >= 1 and x1 + x2 <= 0.
  qp = unconstrained(H, VectorXd::Zero(2));
  qp.Ai = MatrixXd::Ones(2, 2);
  qp.cl = VectorXd{{1.0, -kInf}};
  qp.cu = VectorXd{{kInf, 0.0}};
  EXPECT_EQ(run(qp).info.status, QpStatus::Infeasible);

  // Inconsistent duplicated equalities x1 = 1 and x1 = 2.
  qp = unconstrained(H, VectorXd::Zero(2));
  qp.Ae = MatrixXd{{1.0, 0.0}, {1.0, 0.0}};
  qp.be = VectorXd{{1.0, 2.0}};
  EXPECT_EQ(run(qp).info.status, QpStatus::Infeasible);

  // Random boxes with a row demanding more than its maximum over the box (+ margin): infeasible
  // by construction; the same row asking for slightly less than the maximum is feasible.
  Random random(3);
  for (int trial = 0; trial < 30 * test_scale(); ++trial) {
    const int n = random.integer(2, 20);
    Qp box = random.problem(n, 0, random.integer(0, n), false);
    box.xl = box.x_feasible - random.uniform_vector(n, 0.1, 1.0);
    box.xu = box.x_feasible + random.uniform_vector(n, 0.1, 1.0);
    const VectorXd a = random.gaussian(1, n).transpose();
    const double row_max = (a.array().max(0.0) * box.xu.array() + a.array().min(0.0) * box.xl.array()).sum();
    box.Ai.conservativeResize(box.Ai.rows() + 1, n);
    box.Ai.bottomRows(1) = a.transpose();
    box.cl.conservativeResize(box.cl.size() + 1);
    box.cu.conservativeResize(box.cu.size() + 1);
    box.cu.tail(1).setConstant(kInf);
    box.cl.tail(1).setConstant(row_max + 1e-3);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(run(box).info.status, QpStatus::Infeasible);
    // Rows around x_feasible could exclude the box corner; drop them for the feasible twin.
    Qp twin = box;
    twin.Ai = box.Ai.bottomRows(1);
    twin.cl = VectorXd::Constant(1, row_max - 1e-6);
    twin.cu = VectorXd::Constant(1, kInf);
    expect_kkt(twin, run(twin));
  }
}

TEST(DenseQpCases, NonConvexHessian) {
  Random random(4);
  const MatrixXd Q = random.gaussian(3, 3).householderQr().householderQ();
  const MatrixXd indefinite = Q * VectorXd{{1.0, -0.5, 2.0}}.asDiagonal() * Q.transpose();
  const MatrixXd singular = Q * VectorXd{{1.0, 0.0, 2.0}}.asDiagonal() * Q.transpose();  // PSD, rank 2
  for (const MatrixXd& H : {indefinite, singular, MatrixXd(MatrixXd::Zero(3, 3))}) {
    VectorXd x = VectorXd::Constant(3, 7.0);
    hs::DenseQp solver(3, 0, 0);
    const MatrixXd none(0, 3);
    const VectorXd empty(0);
    EXPECT_EQ(solver.solve(H, VectorXd::Ones(3), none, empty, none, empty, empty, empty, empty, x).status,
              QpStatus::NonConvex);
    EXPECT_EQ(x, VectorXd::Constant(3, 7.0));  // untouched
  }
}

TEST(DenseQpCases, InvalidInput) {
  Random random(5);
  const Qp good = random.problem(4, 1, 2, true);
  ASSERT_EQ(run(good).info.status, QpStatus::Solved);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Qp> bad(14, good);
  bad[0].H(1, 0) = nan;
  bad[1].g[2] = nan;
  bad[2].g[2] = kInf;
  bad[3].Ae(0, 1) = nan;
  bad[4].be[0] = kInf;
  bad[5].Ai(1, 3) = nan;
  bad[6].cl[0] = nan;
  bad[7].cl[1] = bad[7].cu[1] + 1.0;  // cl > cu
  bad[8].xl[2] = bad[8].xu[2] + 1.0;  // xl > xu
  bad[9].xu[0] = -kInf;               // upper side at -inf
  bad[10].g.resize(3);                // size mismatch
  bad[11].Ae.resize(1, 3);            // Ae columns != n
  bad[12].xl.resize(0);               // xl, xu of different sizes
  bad[13].cu.resize(1);               // cl, cu of different sizes
  for (std::size_t i = 0; i < bad.size(); ++i) {
    hs::DenseQp solver(4, 1, 2);
    VectorXd x = VectorXd::Constant(4, 7.0);
    const Qp& qp = bad[i];
    EXPECT_EQ(solver.solve(qp.H, qp.g, qp.Ae, qp.be, qp.Ai, qp.cl, qp.cu, qp.xl, qp.xu, x).status,
              QpStatus::InvalidInput)
        << "case " << i;
    EXPECT_EQ(x, VectorXd::Constant(4, 7.0)) << "case " << i;
  }
  // Larger than the construction sizes, or a wrong x size.
  hs::DenseQp small(3, 1, 2);
  VectorXd x(4);
  EXPECT_EQ(small.solve(good.H, good.g, good.Ae, good.be, good.Ai, good.cl, good.cu, good.xl, good.xu, x).status,
            QpStatus::InvalidInput);
  hs::DenseQp fits(4, 1, 2);
  VectorXd short_x(3);
  EXPECT_EQ(fits.solve(good.H, good.g, good.Ae, good.be, good.Ai, good.cl, good.cu, good.xl, good.xu, short_x).status,
            QpStatus::InvalidInput);
  // Invalid settings are reported by solve, not thrown.
  fits.settings().feasibility_tolerance = -1.0;
  EXPECT_EQ(fits.solve(good.H, good.g, good.Ae, good.be, good.Ai, good.cl, good.cu, good.xl, good.xu, x).status,
            QpStatus::InvalidInput);
}

// check_finite = false and compute_residuals = false change nothing but the work done: on valid problems the
// solution, status, active sets and multipliers are bit-identical to the default's, and the skipped QpInfo
// fields are 0; invalid limits and sizes are still refused with the scan off (the NaN scan of the matrices is
// what the caller took over).
TEST(DenseQpCases, SkippedChecksAndResidualsLeaveTheSolutionUnchanged) {
  Random random(17);
  hs::DenseQpSettings lean;
  lean.check_finite = false;
  lean.compute_residuals = false;
  for (int trial = 0; trial < 200; ++trial) {
    const Qp qp = random.problem(random.integer(1, 9), random.integer(0, 3), random.integer(0, 4), random.chance(0.8));
    if (qp.Ae.rows() > qp.n()) continue;
    const Result full = run(qp), skipped = run(qp, lean);
    EXPECT_EQ(full.info.status, skipped.info.status);
    EXPECT_EQ(full.info.iterations, skipped.info.iterations);
    EXPECT_EQ(full.x, skipped.x);
    EXPECT_EQ(full.lambda_eq, skipped.lambda_eq);
    EXPECT_EQ(full.lambda_in, skipped.lambda_in);
    EXPECT_EQ(full.lambda_b, skipped.lambda_b);
    EXPECT_EQ(full.rows, skipped.rows);
    EXPECT_EQ(full.bounds, skipped.bounds);
    EXPECT_EQ(skipped.info.dual_residual, 0.0);
    EXPECT_EQ(skipped.info.primal_residual, 0.0);
    if (full.info.status == QpStatus::Solved) {
      EXPECT_LT(full.info.dual_residual, 1e-8);
    }
  }
  const Qp good = random.problem(4, 1, 2, true);
  std::vector<Qp> bad(3, good);
  bad[0].cl[0] = std::numeric_limits<double>::quiet_NaN();
  bad[1].xl[2] = bad[1].xu[2] + 1.0;
  bad[2].g.resize(3);
  for (const Qp& qp : bad) EXPECT_EQ(run(qp, lean).info.status, QpStatus::InvalidInput);
}

TEST(DenseQpCases, SettingsValidation) {
  EXPECT_EQ(hs::DenseQpSettings{}.validate(), nullptr);
  hs::DenseQpSettings s;
  s.max_iterations = -1;
  EXPECT_NE(s.validate(), nullptr);
  s = {};
  s.feasibility_tolerance = 0.0;
  EXPECT_NE(s.validate(), nullptr);
  s = {};
  s.dependence_tolerance = 1.0;
  EXPECT_NE(s.validate(), nullptr);
}

TEST(DenseQpCases, StatusNames) {
  EXPECT_STREQ(hs::to_string(QpStatus::Solved), "solved");
  EXPECT_STREQ(hs::to_string(QpStatus::Infeasible), "infeasible");
  EXPECT_STREQ(hs::to_string(QpStatus::MaxIterations), "max iterations");
  EXPECT_STREQ(hs::to_string(QpStatus::NonConvex), "non-convex");
  EXPECT_STREQ(hs::to_string(QpStatus::InvalidInput), "invalid input");
}

TEST(DenseQpCases, MaxIterationsReported) {
  Random random(6);
  const Qp qp = random.problem(20, 0, 30, true);
  ASSERT_GT(run(qp).info.iterations, 2);
  hs::DenseQpSettings settings;
  settings.max_iterations = 2;
  const Result r = run(qp, settings);
  EXPECT_EQ(r.info.status, QpStatus::MaxIterations);
  EXPECT_EQ(r.info.iterations, 2);
}

TEST(DenseQpCases, RedundantEqualities) {
  Random random(8);
  const int n = 6;
  Qp reduced = unconstrained(random.spd(n), random.gaussian(n, 1));
  reduced.Ae = random.gaussian(2, n);
  reduced.be = random.gaussian(2, 1);
  Qp redundant = reduced;  // rows a, b, a, 2a, a + b with consistent right-hand sides
  redundant.Ae = MatrixXd(5, n);
  redundant.Ae << reduced.Ae, reduced.Ae.row(0), 2.0 * reduced.Ae.row(0), reduced.Ae.row(0) + reduced.Ae.row(1);
  redundant.be = VectorXd{{reduced.be[0], reduced.be[1], reduced.be[0], 2.0 * reduced.be[0], reduced.be.sum()}};
  MatrixXd k(n + 2, n + 2);
  k << reduced.H, -reduced.Ae.transpose(), reduced.Ae, MatrixXd::Zero(2, 2);
  VectorXd rhs(n + 2);
  rhs << -reduced.g, reduced.be;
  const VectorXd expected = k.fullPivLu().solve(rhs).head(n);
  const Result r = run(redundant);
  ASSERT_EQ(r.info.status, QpStatus::Solved);
  EXPECT_LE((r.x - expected).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LE(r.info.dual_residual, 1e-10);  // some valid multipliers, whichever rows got them
}

// More constraints than variables active at one vertex: rows and bounds all pass through x0
// and g is built from a non-negative combination of their normals, so x0 is the optimum.
TEST(DenseQpCases, DegenerateVertex) {
  Random random(9);
  for (int trial = 0; trial < 20 * test_scale(); ++trial) {
    const int n = random.integer(2, 10), m = 2 * n;
    Qp qp = random.problem(n, random.integer(0, n / 2), m, true);
    const VectorXd& x0 = qp.x_feasible;
    VectorXd force = -qp.H * x0;
    const VectorXd ax0 = qp.Ai * x0;
    for (int i = 0; i < m; ++i) {
      qp.cl[i] = ax0[i];
      qp.cu[i] = random.chance(0.5) ? kInf : ax0[i] + random.uniform(0.0, 1.0);
      if (random.chance(0.7)) force += random.uniform(0.0, 2.0) * qp.Ai.row(i).transpose();
    }
    for (int j = 0; j < n; ++j) {
      if (random.chance(0.5)) continue;
      qp.xl[j] = x0[j];
      force[j] += random.uniform(0.0, 2.0);
    }
    qp.g = force + qp.Ae.transpose() * random.gaussian(int(qp.Ae.rows()), 1);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Result r = run(qp);
    expect_kkt(qp, r);
    EXPECT_LE((r.x - x0).lpNorm<Eigen::Infinity>(), 1e-8);
  }
}

// Integer data in {-1, 0, 1} with integer limits: duplicated and parallel rows, and vertices
// where many constraints meet, are common; the solution must still satisfy KKT.
TEST(DenseQpCases, DegenerateIntegerProblems) {
  Random random(13);
  for (int trial = 0; trial < 200 * test_scale(); ++trial) {
    const int n = random.integer(2, 8), m_eq = random.integer(0, 2), m_in = random.integer(n, 4 * n);
    Qp qp = random.problem(n, m_eq, m_in, true);
    VectorXd x0(n);
    for (int j = 0; j < n; ++j) x0[j] = random.integer(-1, 1);
    auto integer_matrix = [&](int rows) {
      MatrixXd m(rows, n);
      for (int k = 0; k < m.size(); ++k) m.data()[k] = random.integer(-1, 1);
      return m;
    };
    qp.Ae = integer_matrix(m_eq);
    qp.be = qp.Ae * x0;
    qp.Ai = integer_matrix(m_in);
    const VectorXd ax0 = qp.Ai * x0;
    for (int i = 0; i < m_in; ++i) {
      qp.cl[i] = random.chance(0.2) ? -kInf : ax0[i] - random.integer(0, 1);
      qp.cu[i] = random.chance(0.2) ? kInf : ax0[i] + random.integer(0, 1);
    }
    for (int j = 0; j < n; ++j) {
      qp.xl[j] = x0[j] - random.integer(0, 1);
      qp.xu[j] = x0[j] + random.integer(0, 1);
    }
    qp.H = MatrixXd::Identity(n, n) + 0.5 * MatrixXd::Identity(n, n) * random.integer(0, 2);
    for (int j = 0; j < n; ++j) qp.g[j] = random.integer(-3, 3);
    qp.x_feasible = x0;
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_kkt(qp, run(qp));
  }
}

// x1 + x2 <= 1, 2 x1 + 2 x2 <= 2, x1 <= 0.5, x2 <= 0.5 all hold with equality at the optimum
// (0.5, 0.5) of min 0.5 |x - (2, 2)|^2; the four normals span only two dimensions.
TEST(DenseQpCases, LinearlyDependentActiveConstraints) {
  Qp qp = unconstrained(MatrixXd::Identity(2, 2), VectorXd{{-2.0, -2.0}});
  qp.Ai = MatrixXd{{1.0, 1.0}, {2.0, 2.0}, {1.0, 0.0}, {0.0, 1.0}};
  qp.cl = VectorXd::Constant(4, -kInf);
  qp.cu = VectorXd{{1.0, 2.0, 0.5, 0.5}};
  qp.xl = VectorXd::Constant(2, -kInf);
  qp.xu = VectorXd::Constant(2, 0.5);  // the bounds duplicate rows 3 and 4
  const Result r = run(qp);
  expect_kkt(qp, r);
  EXPECT_LE((r.x - VectorXd::Constant(2, 0.5)).lpNorm<Eigen::Infinity>(), 1e-12);
}

// Rows and bounds with both sides infinite change nothing: the answer is still -H^-1 g.
TEST(DenseQpCases, UnboundedSidesIgnored) {
  Random random(10);
  const int n = 8;
  Qp qp = unconstrained(random.spd(n), random.gaussian(n, 1));
  qp.Ai = random.gaussian(5, n);
  qp.cl = VectorXd::Constant(5, -kInf);
  qp.cu = VectorXd::Constant(5, kInf);
  qp.xl = VectorXd::Constant(n, -kInf);
  qp.xu = VectorXd::Constant(n, kInf);
  const Result r = run(qp);
  ASSERT_EQ(r.info.status, QpStatus::Solved);
  EXPECT_LE((r.x + qp.H.colPivHouseholderQr().solve(qp.g)).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_EQ(r.info.active_count, 0);
}

// ---------------------------------------------------------------------------------------------
// 5. Warm start: same answers as a cold solver, on a drifting sequence like a control loop.

TEST(DenseQpWarmStart, DriftingSequenceMatchesColdStart) {
  Random random(11);
  for (int sequence = 0; sequence < 5 * test_scale(); ++sequence) {
    const int n = random.integer(5, 25);
    const int m_eq = random.integer(0, n / 3), m_in = random.integer(0, n);
    Qp qp = random.problem(n, m_eq, m_in, true);
    const VectorXd lower_margin = qp.x_feasible - qp.xl, upper_margin = qp.xu - qp.x_feasible;
    const VectorXd row_low = qp.Ai * qp.x_feasible - qp.cl, row_high = qp.cu - qp.Ai * qp.x_feasible;
    hs::DenseQp warm(n, m_eq, m_in);
    hs::DenseQpSettings cold_settings;
    cold_settings.warm_start = false;
    hs::DenseQp cold(n, m_eq, m_in, cold_settings);
    int warm_iterations = 0, cold_iterations = 0;
    for (int tick = 0; tick < 40; ++tick) {
      // The feasible point and the objective drift; the limits move with the point.
      qp.x_feasible += 0.02 * random.gaussian(n, 1);
      qp.g += 0.05 * random.gaussian(n, 1);
      qp.be = qp.Ae * qp.x_feasible;
      qp.xl = qp.x_feasible - lower_margin;
      qp.xu = qp.x_feasible + upper_margin;
      qp.cl = qp.Ai * qp.x_feasible - row_low;
      qp.cu = qp.Ai * qp.x_feasible + row_high;
      SCOPED_TRACE("sequence " + std::to_string(sequence) + " tick " + std::to_string(tick));
      const Result w = run(warm, qp), c = run(cold, qp);
      expect_kkt(qp, w);
      ASSERT_EQ(c.info.status, QpStatus::Solved);
      // A strictly convex QP has one solution; both are exact up to rounding (~1e-13).
      EXPECT_LE((w.x - c.x).lpNorm<Eigen::Infinity>(), 1e-9);
      warm_iterations += w.info.iterations;
      cold_iterations += c.info.iterations;
    }
    EXPECT_LT(warm_iterations, cold_iterations);
  }
}

TEST(DenseQpWarmStart, IdenticalProblemNeedsNoIteration) {
  Random random(12);
  const Qp qp = random.problem(15, 4, 15, true);
  hs::DenseQp solver(15, 4, 15);
  const Result first = run(solver, qp);
  ASSERT_EQ(first.info.status, QpStatus::Solved);
  ASSERT_GT(first.info.iterations, 0);
  const Result second = run(solver, qp);
  ASSERT_EQ(second.info.status, QpStatus::Solved);
  EXPECT_EQ(second.info.iterations, 0);
  EXPECT_LE((second.x - first.x).lpNorm<Eigen::Infinity>(), 1e-12);
  // Sides of the guess that became unbounded are skipped.
  Qp relaxed = qp;
  for (int i = 0; i < qp.Ai.rows(); ++i) {
    if (second.rows[i] == ActiveSide::Lower) relaxed.cl[i] = -kInf;
    if (second.rows[i] == ActiveSide::Upper) relaxed.cu[i] = kInf;
  }
  for (int j = 0; j < qp.n(); ++j) {
    if (second.bounds[j] == ActiveSide::Lower) relaxed.xl[j] = -kInf;
    if (second.bounds[j] == ActiveSide::Upper) relaxed.xu[j] = kInf;
  }
  expect_kkt(relaxed, run(solver, relaxed));
  // A different size discards the guess and still solves correctly.
  const Qp other = random.problem(10, 2, 5, true);
  expect_kkt(other, run(solver, other));
}

}  // namespace
