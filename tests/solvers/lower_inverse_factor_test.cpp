// LowerInverseFactor against B itself: F' B F = I and F lower triangular after factorise(), and after every one of
// a sequence of BFGS updates, with B+ formed by the direct formula (Nocedal & Wright eq 6.19) independently of the
// factor's O(n^2) column rotations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "holotrack/solvers/lower_inverse_factor.hpp"
#include "support/gaussian_matrix.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

double strictly_upper_max(const Eigen::MatrixXd& F) {
  double worst = 0.0;
  for (int j = 0; j < F.cols(); ++j)
    for (int i = 0; i < j; ++i) worst = std::max(worst, std::abs(F(i, j)));
  return worst;
}

TEST(LowerInverseFactor, FactoriseAndBfgsUpdatesKeepFtBFIdentity) {
  std::mt19937 rng(61);
  std::normal_distribution<double> g;
  auto random = [&](int r, int c) { return test::gaussian_matrix(rng, g, r, c); };
  double worst_factorise = 0.0, worst_update = 0.0;
  int updates = 0;
  solvers::LowerInverseFactor factor(40);
  for (int trial = 0; trial < test::scaled_count(40); ++trial) {
    const int n = std::uniform_int_distribution<int>(1, 40)(rng);
    const Eigen::MatrixXd M = random(n, n);
    Eigen::MatrixXd B = M * M.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    ASSERT_TRUE(factor.factorise(B));
    ASSERT_EQ(factor.size(), n);
    Eigen::MatrixXd F = factor.matrix();
    EXPECT_EQ(strictly_upper_max(F), 0.0);
    worst_factorise = std::max(worst_factorise, (F.transpose() * B * F - I).lpNorm<Eigen::Infinity>());
    // Curvature pairs from a fixed SPD "true Hessian" A, as a quasi-Newton method sees them (s'y > 0).
    const Eigen::MatrixXd R = random(n, n);
    const Eigen::MatrixXd A = R * R.transpose() / n + 0.5 * I;
    for (int k = 0; k < 30; ++k) {
      const Eigen::VectorXd s = random(n, 1);
      const Eigen::VectorXd y = A * s;
      const Eigen::VectorXd Bs = B * s;
      B += y * y.transpose() / s.dot(y) - Bs * Bs.transpose() / s.dot(Bs);
      ASSERT_TRUE(factor.bfgs_update(s, y));
      F = factor.matrix();
      EXPECT_EQ(strictly_upper_max(F), 0.0);
      // Rounding only (measured 4e-15 over all updates, cond(B) <~ 1e3); 1e-11 leaves room for other seeds.
      const double error = (F.transpose() * B * F - I).lpNorm<Eigen::Infinity>();
      EXPECT_LT(error, 1e-11) << "n " << n << " update " << k;
      worst_update = std::max(worst_update, error);
      ++updates;
    }
  }
  EXPECT_LT(worst_factorise, 1e-12);
  std::cout << "[ max err  ] |F'BF - I|: factorise " << worst_factorise << ", after " << updates << " BFGS updates "
            << worst_update << "\n";
}

TEST(LowerInverseFactor, RefusesWhatItCannotFactor) {
  solvers::LowerInverseFactor factor(3);
  Eigen::MatrixXd B = Eigen::MatrixXd::Identity(3, 3);
  B(2, 2) = -1.0;
  EXPECT_FALSE(factor.factorise(B));                                // indefinite
  EXPECT_FALSE(factor.factorise(Eigen::MatrixXd::Identity(4, 4)));  // too large
  B(2, 2) = 1e-30;
  EXPECT_FALSE(factor.factorise(B));  // numerically singular
  ASSERT_TRUE(factor.factorise(Eigen::MatrixXd::Identity(3, 3)));
  const Eigen::Vector3d s(1.0, 0.0, 0.0);
  EXPECT_FALSE(factor.bfgs_update(s, -s));  // s'y < 0: no BFGS update
  // B = I, s = e_1, y = 2 e_1: B+ = diag(2, 1, 1), so F = diag(1/sqrt(2), 1, 1) up to column signs.
  ASSERT_TRUE(factor.bfgs_update(s, 2.0 * s));
  const Eigen::MatrixXd F = factor.matrix();
  EXPECT_NEAR(std::abs(F(0, 0)), 1.0 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(
      (F * F.transpose() - Eigen::Vector3d(0.5, 1.0, 1.0).asDiagonal().toDenseMatrix()).lpNorm<Eigen::Infinity>(), 0.0,
      1e-15);
}

// The shared step of DenseQp's start factor and factorise(): L L' = B and W = L^-T, upper triangular, against the
// products themselves; and the refusals of the pivot test (a NaN among them, which Cholesky alone lets through).
TEST(CholeskyInverseTranspose, FactorsAndInvertsWhatIsPositiveDefinite) {
  std::mt19937 rng(62);
  std::normal_distribution<double> g;
  double worst_product = 0.0, worst_inverse = 0.0;
  for (int trial = 0; trial < test::scaled_count(40); ++trial) {
    const int n = std::uniform_int_distribution<int>(1, 40)(rng);
    const Eigen::MatrixXd M = test::gaussian_matrix(rng, g, n, n);
    const Eigen::MatrixXd B = M * M.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd L = B, W(n, n);
    L.triangularView<Eigen::StrictlyUpper>().setConstant(7.0);  // only the lower triangle may be read
    ASSERT_TRUE(solvers::cholesky_inverse_transpose(L, W));
    const Eigen::MatrixXd lower = L.triangularView<Eigen::Lower>();
    EXPECT_EQ(strictly_upper_max(W.transpose()), 0.0);  // W upper triangular, exactly
    worst_product = std::max(worst_product, (lower * lower.transpose() - B).lpNorm<Eigen::Infinity>());
    worst_inverse =
        std::max(worst_inverse, (W.transpose() * lower - Eigen::MatrixXd::Identity(n, n)).lpNorm<Eigen::Infinity>());
  }
  // Rounding only: |B| is O(1) and cond(B) below about 1e3 (the 0.1 I), so 1e-12 leaves a margin of 100 over eps n.
  EXPECT_LT(worst_product, 1e-12);
  EXPECT_LT(worst_inverse, 1e-12);

  Eigen::MatrixXd L(2, 2), W(2, 2);
  L << 1.0, 0.0, 0.0, -1.0;
  EXPECT_FALSE(solvers::cholesky_inverse_transpose(L, W));  // indefinite
  L << 1.0, 0.0, 0.0, 1e-30;
  EXPECT_FALSE(solvers::cholesky_inverse_transpose(L, W));  // pivot^2 below 16 n eps max(B_ii)
  L << 1.0, 0.0, std::nan(""), 1.0;
  EXPECT_FALSE(solvers::cholesky_inverse_transpose(L, W));  // not finite
}

}  // namespace
}  // namespace holotrack
