// bench/support/stage_kkt.hpp, the working-set solve over the stages behind docs/performance.md's "A stagewise QP at
// these sizes": on random programs with the horizon's structure (B = Q + sum_k E_k' H_k E_k, rows local to a stage),
// its step and multipliers against the dense KKT system of the same QP solved by a pivoting LU, and its refusals.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "support/gaussian_matrix.hpp"
#include "support/stage_kkt.hpp"

namespace holotrack::bench {
namespace {

constexpr int b = 7;

struct Program {
  Eigen::MatrixXd B;
  StageKkt::RowMatrix W;
  Eigen::VectorXd g, w;
};

// B: the smoothing and velocity terms 2 w_v I + 2 w_s D'D (D the differences u_k - u_k-1), plus for each stage a
// random positive semidefinite H_k on z_k = (v_k, u_k), v_k = u_0 + ... + u_k, plus mu I. Rows per stage: `equalities`
// rows C_v v_k + C_x u_k (the linearised task), one joint-limit row e_i'v_k, one trust row e_i'(u_k - u_k-1) and one
// bound e_i'u_k when `extra` (at most 7 a stage).
Program random_program(int N, int equalities, bool extra, std::mt19937& rng) {
  std::normal_distribution<double> gauss;
  const int n = N * b;
  Program p;
  p.B = 1e-3 * Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k < N; ++k) {
    p.B.block(k * b, k * b, b, b).diagonal().array() += 2.0 * 0.01 + 2.0 * 0.5 * (k + 1 < N ? 2.0 : 1.0);
    if (k + 1 < N) {
      p.B.block(k * b, (k + 1) * b, b, b).diagonal().array() -= 2.0 * 0.5;
      p.B.block((k + 1) * b, k * b, b, b).diagonal().array() -= 2.0 * 0.5;
    }
    const Eigen::MatrixXd R = test::gaussian_matrix(rng, gauss, 2 * b, 2 * b);
    const Eigen::MatrixXd H = R * R.transpose() / (2 * b);
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(2 * b, n);  // z_k = E_k U
    for (int j = 0; j <= k; ++j) E.block(0, j * b, b, b).setIdentity();
    E.block(b, k * b, b, b).setIdentity();
    p.B += E.transpose() * H * E;
  }
  p.g = test::gaussian_matrix(rng, gauss, n, 1);
  const int per_stage = equalities + (extra ? 3 : 0);
  p.W = Eigen::MatrixXd::Zero(N * per_stage, n);
  int row = 0;
  for (int k = 0; k < N; ++k) {
    const Eigen::MatrixXd Cv = test::gaussian_matrix(rng, gauss, equalities, b);
    const Eigen::MatrixXd Cx = test::gaussian_matrix(rng, gauss, equalities, b);
    for (int i = 0; i < equalities; ++i, ++row) {
      for (int j = 0; j <= k; ++j) p.W.row(row).segment(j * b, b) = Cv.row(i);
      p.W.row(row).segment(k * b, b) += Cx.row(i);
    }
    if (!extra) continue;
    const int joint = k % b;
    for (int j = 0; j <= k; ++j) p.W(row, j * b + joint) = 0.05;  // T e_i'v_k
    ++row;
    p.W(row, k * b + (joint + 1) % b) = 1.0;  // e_i'(u_k - u_k-1)
    if (k > 0) p.W(row, (k - 1) * b + (joint + 1) % b) = -1.0;
    ++row;
    p.W(row++, k * b + (joint + 2) % b) = 1.0;  // a bound on u_k
  }
  p.w = test::gaussian_matrix(rng, gauss, p.W.rows(), 1);
  return p;
}

TEST(StageKkt, MeetsTheDenseKktSolutionOfTheSameWorkingSet) {
  std::mt19937 rng(71);
  double worst_d = 0.0, worst_lambda = 0.0, worst_band = 0.0;
  for (const int N : {1, 2, 3, 10, 20}) {
    for (const int equalities : {0, 2, 4}) {
      for (const bool extra : {false, true}) {
        // Seven random rows a stage leave no freedom, and over 10 stages their recursion u_k = E_k^-1 (e_k - D_k x_k)
        // amplifies like a product of random matrices (dense KKT residual 4e-7 at N = 10, 1.6 at N = 20): ill-posed for
        // both solves, so the full stages are checked at N <= 3 only (and in the test below).
        if (extra && equalities == 4 && N > 3) continue;
        const Program p = random_program(N, equalities, extra, rng);
        const int n = N * b, c = int(p.W.rows());
        worst_band = std::max(worst_band, off_band_in_sums(p.B));
        Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + c, n + c);
        K.topLeftCorner(n, n) = p.B;
        K.topRightCorner(n, c) = p.W.transpose();
        K.bottomLeftCorner(c, n) = p.W;
        Eigen::VectorXd rhs(n + c);
        rhs << -p.g, p.w;
        const Eigen::VectorXd dense = K.fullPivLu().solve(rhs);  // (d, -lambda)
        StageKkt kkt(N);
        Eigen::VectorXd d(n), lambda(c);
        ASSERT_TRUE(kkt.solve(p.B, p.g, p.W, p.w, d, lambda)) << N << " " << equalities << " " << extra;
        const double d_scale = dense.head(n).lpNorm<Eigen::Infinity>();
        const double l_scale = std::max(1.0, dense.tail(c).lpNorm<Eigen::Infinity>());
        worst_d = std::max(worst_d, (d - dense.head(n)).lpNorm<Eigen::Infinity>() / d_scale);
        if (c > 0) worst_lambda = std::max(worst_lambda, (lambda + dense.tail(c)).lpNorm<Eigen::Infinity>() / l_scale);
        // The KKT conditions themselves, from the definitions: B d + g = W' lambda and W d = w.
        EXPECT_LT((p.B * d + p.g - p.W.transpose() * lambda).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + d_scale));
        if (c > 0) {
          EXPECT_LT((p.W * d - p.w).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + d_scale));
        }
      }
    }
  }
  // Both solves are backward stable; with B's condition number about 1e5 (mu = 1e-3 against the stage terms' O(10))
  // and the rows' own, the difference measured 2e-10 at worst: 1e-8 leaves a margin of 50.
  EXPECT_LT(worst_d, 1e-8);
  EXPECT_LT(worst_lambda, 1e-8);
  EXPECT_LT(worst_band, 1e-14);  // B is banded in the sums: its far blocks cancel to rounding
  std::cout << "[ max err  ] stage KKT against dense: d " << worst_d << ", lambda " << worst_lambda
            << ", off-band blocks " << worst_band << "\n";
}

TEST(StageKkt, RefusesRowsItCannotResolveStageByStage) {
  std::mt19937 rng(72);
  const int N = 4, n = N * b;
  const Program p = random_program(N, 4, true, rng);  // 7 rows a stage: the most u_k can meet
  StageKkt kkt(N);
  Eigen::VectorXd d(n), lambda(p.W.rows());
  ASSERT_TRUE(kkt.solve(p.B, p.g, p.W, p.w, d, lambda));
  const auto with_row = [&](const StageKkt::RowMatrix& W, const Eigen::RowVectorXd& row) {
    StageKkt::RowMatrix out(W.rows() + 1, n);
    out << W, row;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(out.rows()), multipliers(out.rows());
    w.head(W.rows()) = p.w.head(W.rows());
    return kkt.solve(p.B, p.g, out, w, d, multipliers);
  };
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
  row(2 * b) = 1.0;  // an eighth row in stage 2
  EXPECT_FALSE(with_row(p.W, row));
  // Stages 0-2 full, and in stage 3 a row on u_0 and u_3 alone: its blocks before stage 2 differ (e_0 on u_0, 0 on
  // u_1), so it is not a_v'v_2 + a_p'u_2 + a_u'u_3 for any a_v, a_p.
  const StageKkt::RowMatrix first_three = p.W.topRows(3 * 7);
  row.setZero();
  row(0) = 1.0;
  row(3 * b) = 1.0;
  EXPECT_FALSE(with_row(first_three, row));
  row(b) = 1.0;  // with u_1 and u_2 reached alike it is e_0'v_2 + e_0'u_3: accepted
  row(2 * b) = 1.0;
  EXPECT_TRUE(with_row(first_three, row));
  // A stage-0 row twice: dependent in u_0.
  EXPECT_FALSE(with_row(p.W.topRows(1), p.W.row(0)));
}

}  // namespace
}  // namespace holotrack::bench
