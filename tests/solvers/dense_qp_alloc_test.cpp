// DenseQp::solve does no heap allocation. Eigen allocates with malloc (not operator new) and the
// solver is compiled without EIGEN_RUNTIME_NO_MALLOC, so this file counts calls to malloc,
// calloc and realloc by defining them for the test executable and forwarding to glibc.
// operator new goes through malloc too, so it is counted as well.
#include "holotrack/solvers/dense_qp.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <random>

#include "support/allocation_counter.hpp"

namespace {

namespace hs = holotrack::solvers;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Calls f and returns how many allocations it made.
template <typename F>
long allocations_during(F&& f) {
#ifdef HOLOTRACK_COUNT_MALLOC
  const long before = holotrack::test::allocation_count();
  f();
  return holotrack::test::allocation_count() - before;
#else
  f();
  return -1;
#endif
}

// A feasible random QP around x0 with active bounds and rows (as in the control loop).
struct Problem {
  MatrixXd H, Ae, Ai;
  VectorXd g, be, cl, cu, xl, xu;

  Problem(int n, int m_eq, int m_in, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    auto gaussian = [&](int rows, int cols) {
      MatrixXd m(rows, cols);
      for (int k = 0; k < m.size(); ++k) m.data()[k] = normal(rng);
      return m;
    };
    const VectorXd x0 = gaussian(n, 1);
    const MatrixXd M = gaussian(n, n);
    H = M * M.transpose() / n + 0.1 * MatrixXd::Identity(n, n);
    g = -H * (x0 + 2.0 * gaussian(n, 1));
    Ae = gaussian(m_eq, n);
    be = Ae * x0;
    Ai = gaussian(m_in, n) / std::sqrt(double(n));
    cl = Ai * x0 - VectorXd::Constant(m_in, 0.3);
    cu = Ai * x0 + VectorXd::Constant(m_in, 0.3);
    if (m_in > 0) cu[0] = kInf;
    xl = x0 - VectorXd::Constant(n, 0.5);
    xu = x0 + VectorXd::Constant(n, 0.5);
  }
};

TEST(DenseQpAllocation, CounterSeesEigenAllocations) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  // Proves the counter works: a dynamic Eigen vector must be seen.
  EXPECT_GT(allocations_during([] {
              VectorXd v = VectorXd::Ones(100);
              EXPECT_EQ(v.sum(), 100.0);
            }),
            0);
}

TEST(DenseQpAllocation, SolveDoesNotAllocate) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  struct Size {
    int n, m_eq, m_in;
  };
  for (const Size s : {Size{7, 3, 0}, Size{20, 10, 5}, Size{56, 3, 20}, Size{300, 100, 300}}) {
    hs::DenseQp solver(s.n, s.m_eq, s.m_in);
    for (unsigned seed = 0; seed < 3; ++seed) {  // the first solve is cold, later ones warm
      const Problem p(s.n, s.m_eq, s.m_in, seed);
      VectorXd x(s.n);
      hs::QpInfo info;
      EXPECT_EQ(allocations_during([&] { info = solver.solve(p.H, p.g, p.Ae, p.be, p.Ai, p.cl, p.cu, p.xl, p.xu, x); }),
                0)
          << "n = " << s.n;
      EXPECT_EQ(info.status, hs::QpStatus::Solved);
      EXPECT_GT(info.iterations, 0);
    }
  }
}

TEST(DenseQpAllocation, SmallerProblemsAndFailuresDoNotAllocate) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#endif
  hs::DenseQp solver(30, 10, 30);
  const Problem p(12, 4, 0, 5);  // smaller than the maxima, no rows at all
  const MatrixXd no_rows(0, 12);
  const VectorXd empty(0);
  VectorXd x(12);
  auto solve = [&](const MatrixXd& H, const VectorXd& xl, const VectorXd& xu) {
    hs::QpInfo info;
    const long count =
        allocations_during([&] { info = solver.solve(H, p.g, p.Ae, p.be, no_rows, empty, empty, xl, xu, x); });
    EXPECT_EQ(count, 0) << hs::to_string(info.status);
    return info.status;
  };
  EXPECT_EQ(solve(p.H, p.xl, p.xu), hs::QpStatus::Solved);
  EXPECT_EQ(solve(p.H, empty, empty), hs::QpStatus::Solved);      // no bounds
  EXPECT_EQ(solve(-p.H, p.xl, p.xu), hs::QpStatus::NonConvex);    // Cholesky fails
  EXPECT_EQ(solve(p.H, p.xu, p.xl), hs::QpStatus::InvalidInput);  // xl > xu
  const VectorXd point = p.xl.array() + 10.0;                     // a single point off the equalities' plane
  EXPECT_EQ(solve(p.H, point, point), hs::QpStatus::Infeasible);
}

}  // namespace
