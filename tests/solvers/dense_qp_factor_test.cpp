// DenseQp::solve_with_inverse_factor against DenseQp::solve: any F with F' H F = I (here L^-T times a random
// orthogonal matrix, so not triangular) gives the same solution, multipliers and active set as the solver's
// own factorisation, on random strictly convex QPs with equalities, two-sided rows and bounds; and a lower-triangular
// F (the reversed Cholesky factor the receding-horizon SQP passes) on staircase constraints (rows of stage k reach
// stages 0..k only), where compute_d and add_active skip the trailing zeros.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <random>

#include "holotrack/solvers/dense_qp.hpp"
#include "support/gaussian_matrix.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

TEST(DenseQpInverseFactor, AnyInverseFactorGivesTheSameSolution) {
  std::mt19937 rng(51);
  std::normal_distribution<double> g;
  auto random = [&](int r, int c) { return test::gaussian_matrix(rng, g, r, c); };
  int solved = 0;
  double worst = 0.0;
  for (int trial = 0; trial < test::scaled_count(300); ++trial) {
    const int n = std::uniform_int_distribution<int>(2, 12)(rng);
    const int m_eq = std::uniform_int_distribution<int>(0, n / 2)(rng),
              m_in = std::uniform_int_distribution<int>(0, n)(rng);
    const Eigen::MatrixXd M = random(n, n);
    const Eigen::MatrixXd H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd gvec = random(n, 1);
    const Eigen::MatrixXd Ae = random(m_eq, n), Ai = random(m_in, n);
    const Eigen::VectorXd x0 = 0.3 * random(n, 1);  // a feasible point the constraints are built around
    const Eigen::VectorXd be = Ae * x0;
    const Eigen::VectorXd cl = (Ai * x0).array() - 0.5, cu = (Ai * x0).array() + 0.5;
    const Eigen::VectorXd xl = x0.array() - 0.4, xu = x0.array() + 0.4;
    const Eigen::MatrixXd L = H.llt().matrixL();
    const Eigen::MatrixXd Q = random(n, n).householderQr().householderQ();
    const Eigen::MatrixXd F = L.transpose().triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n)) * Q;
    ASSERT_LT((F.transpose() * H * F - Eigen::MatrixXd::Identity(n, n)).lpNorm<Eigen::Infinity>(), 1e-8);
    solvers::DenseQp a(n, m_eq, m_in), b(n, m_eq, m_in);
    Eigen::VectorXd xa(n), xb(n);
    const auto ia = a.solve(H, gvec, Ae, be, Ai, cl, cu, xl, xu, xa);
    const auto ib = b.solve_with_inverse_factor(F, H, gvec, Ae, be, Ai, cl, cu, xl, xu, xb);
    ASSERT_EQ(ia.status, ib.status);
    if (ia.status != solvers::QpStatus::Solved) continue;
    ++solved;
    // Both are the unique minimiser of a strictly convex QP; F differs from the solver's L^-T by an orthogonal
    // factor, which changes the rounding only: 1e-9 relative to the solution's size (cond(H) <~ 1e4 here).
    const double scale = 1.0 + xa.cwiseAbs().maxCoeff();
    EXPECT_LT((xa - xb).lpNorm<Eigen::Infinity>(), 1e-9 * scale);
    EXPECT_EQ(std::vector<solvers::ActiveSide>(a.bound_active_set().begin(), a.bound_active_set().end()),
              std::vector<solvers::ActiveSide>(b.bound_active_set().begin(), b.bound_active_set().end()));
    worst = std::max(worst, (xa - xb).lpNorm<Eigen::Infinity>() / scale);
  }
  EXPECT_GT(solved, test::scaled_count(200));  // the constraints are built around a feasible point
  std::cout << "[ max err  ] solve_with_inverse_factor vs solve: " << worst << " over " << solved << " QPs\n";
}

TEST(DenseQpInverseFactor, LowerTriangularFactorOnStaircaseRows) {
  std::mt19937 rng(52);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto random = [&](int r, int c) { return test::gaussian_matrix(rng, g, r, c); };
  int solved = 0, active_rows = 0;
  double worst = 0.0;
  for (int trial = 0; trial < test::scaled_count(200); ++trial) {
    // N stages of n_stage variables, m_stage equalities and m_stage_in rows per stage, like HorizonProblem.
    const int N = std::uniform_int_distribution<int>(1, 6)(rng),
              n_stage = std::uniform_int_distribution<int>(2, 7)(rng);
    const int m_stage = std::uniform_int_distribution<int>(0, std::min(4, n_stage - 1))(rng);
    const int m_stage_in = std::uniform_int_distribution<int>(0, n_stage)(rng);
    const int n = N * n_stage, m_eq = N * m_stage, m_in = N * m_stage_in;
    const Eigen::MatrixXd M = random(n, n);
    const Eigen::MatrixXd H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd gvec = random(n, 1);
    Eigen::MatrixXd Ae = Eigen::MatrixXd::Zero(m_eq, n), Ai = Eigen::MatrixXd::Zero(m_in, n);
    for (int k = 0; k < N; ++k) {
      const int reach = (k + 1) * n_stage;
      Ae.block(k * m_stage, 0, m_stage, reach) = random(m_stage, reach);
      Ai.block(k * m_stage_in, 0, m_stage_in, reach) = random(m_stage_in, reach);
      // Some rows reach less far (trailing zeros inside the stage too) or only the diagonal block.
      for (int r = 0; r < m_stage_in; ++r)
        if (unit(rng) < 0.3) Ai.row(k * m_stage_in + r).segment(k * n_stage, n_stage).setZero();
    }
    const Eigen::VectorXd x0 = 0.3 * random(n, 1);
    const Eigen::VectorXd be = Ae * x0;
    const Eigen::VectorXd cl = (Ai * x0).array() - 0.2, cu = (Ai * x0).array() + 0.2;
    const Eigen::VectorXd xl = x0.array() - 0.3, xu = x0.array() + 0.3;
    // P H P = L L' (P reverses the variables): F = P L^-T P is lower triangular and F' H F = I.
    const Eigen::MatrixXd reversed = H.reverse();
    const Eigen::MatrixXd L = reversed.llt().matrixL();
    const Eigen::MatrixXd W = L.transpose().triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
    const Eigen::MatrixXd F = W.reverse();
    ASSERT_EQ(F.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff(), 0.0);
    ASSERT_LT((F.transpose() * H * F - Eigen::MatrixXd::Identity(n, n)).lpNorm<Eigen::Infinity>(), 1e-8);
    solvers::DenseQp a(n, m_eq, m_in), b(n, m_eq, m_in);
    Eigen::VectorXd xa(n), xb(n);
    const auto ia = a.solve(H, gvec, Ae, be, Ai, cl, cu, xl, xu, xa);
    const auto ib = b.solve_with_inverse_factor(F, H, gvec, Ae, be, Ai, cl, cu, xl, xu, xb);
    ASSERT_EQ(ia.status, ib.status);
    if (ia.status != solvers::QpStatus::Solved) continue;
    ++solved;
    // The unique minimiser either way; the factors differ by an orthogonal matrix (rounding only, cond(H) <~ 1e4).
    const double scale = 1.0 + xa.cwiseAbs().maxCoeff();
    EXPECT_LT((xa - xb).lpNorm<Eigen::Infinity>(), 1e-9 * scale);
    EXPECT_LT((a.equality_multipliers() - b.equality_multipliers()).lpNorm<Eigen::Infinity>(),
              1e-8 * (1.0 + a.equality_multipliers().lpNorm<Eigen::Infinity>()));
    EXPECT_LT(ib.dual_residual, 1e-9 * (1.0 + gvec.lpNorm<Eigen::Infinity>()));
    EXPECT_LT(ib.primal_residual, 1e-9);
    for (int i = 0; i < m_in; ++i) active_rows += a.row_active_set()[i] != solvers::ActiveSide::Inactive;
    worst = std::max(worst, (xa - xb).lpNorm<Eigen::Infinity>() / scale);
  }
  EXPECT_GT(solved, test::scaled_count(150));
  EXPECT_GT(active_rows, 0);  // the rows take part, not only the bounds
  std::cout << "[ max err  ] lower-triangular factor, staircase rows vs solve: " << worst << " over " << solved
            << " QPs\n";
}

TEST(DenseQpInverseFactor, RejectsAFactorOfTheWrongSizeOrNotFinite) {
  solvers::DenseQp qp(3, 0, 0);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3), none(0, 3);
  const Eigen::VectorXd g = Eigen::VectorXd::Ones(3), empty(0);
  Eigen::VectorXd x(3);
  EXPECT_EQ(qp.solve_with_inverse_factor(Eigen::MatrixXd::Identity(2, 2), H, g, none, empty, none, empty, empty, empty,
                                         empty, x)
                .status,
            solvers::QpStatus::InvalidInput);
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(3, 3);
  F(1, 2) = std::nan("");
  EXPECT_EQ(qp.solve_with_inverse_factor(F, H, g, none, empty, none, empty, empty, empty, empty, x).status,
            solvers::QpStatus::InvalidInput);
  EXPECT_EQ(qp.solve_with_inverse_factor(Eigen::MatrixXd::Identity(3, 3), H, g, none, empty, none, empty, empty, empty,
                                         empty, x)
                .status,
            solvers::QpStatus::Solved);
  EXPECT_NEAR(x[0], -1.0, 1e-15);  // min 0.5 |x|^2 + 1'x: x = -1
}

}  // namespace
}  // namespace holotrack
