// solvers::StagewiseHessian against its definition (stagewise_hessian.hpp), rebuilt here from explicit stage maps
// E_k (z_k = (x_0 + ... + x_k, x_k), z_0 = x_0) and the stage derivatives the condensed Jacobians are made of.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "holotrack/solvers/stagewise_hessian.hpp"

namespace holotrack {
namespace {

constexpr int N = 4, b = 3, me = 2, pe = 1;
const solvers::StageStructure kStructure{N, b, me, pe};

// E_k: z_k = E_k x (2b x N b; b x N b for k = 0).
Eigen::MatrixXd stage_map(int k) {
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(k == 0 ? b : 2 * b, N * b);
  for (int j = 0; j <= k; ++j) E.block(0, j * b, b, b).setIdentity();
  if (k > 0) E.block(b, k * b, b, b).setIdentity();
  return E;
}

Eigen::MatrixXd stage_matrix(const solvers::StagewiseHessian& model, int k) {
  const int size = k == 0 ? b : 2 * b;
  return model.stage(k).topLeftCorner(size, size);
}

// One evaluation's stage data: the objective's gradients in v_k and the rows' derivatives in v_k and x_k, and the
// condensed Jacobians they make (block (k, j < k) = D_v, block (k, k) = D_v + D_x; D_x = 0 for k = 0).
struct StageData {
  Eigen::MatrixXd G, J, H;
  std::vector<Eigen::MatrixXd> Jv, Jx, Hv, Hx;
};

StageData random_data(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  const auto random = [&](int r, int c) -> Eigen::MatrixXd {
    return Eigen::MatrixXd::NullaryExpr(r, c, [&] { return normal(rng); });
  };
  StageData d;
  d.G = random(b, N);
  d.J = Eigen::MatrixXd::Zero(N * me, N * b);
  d.H = Eigen::MatrixXd::Zero(N * pe, N * b);
  for (int k = 0; k < N; ++k) {
    d.Jv.push_back(random(me, b));
    d.Hv.push_back(random(pe, b));
    d.Jx.push_back(k == 0 ? Eigen::MatrixXd::Zero(me, b) : random(me, b));
    d.Hx.push_back(k == 0 ? Eigen::MatrixXd::Zero(pe, b) : random(pe, b));
    for (int j = 0; j <= k; ++j) {
      d.J.block(k * me, j * b, me, b) = d.Jv[k] + (j == k ? d.Jx[k] : Eigen::MatrixXd::Zero(me, b));
      d.H.block(k * pe, j * b, pe, b) = d.Hv[k] + (j == k ? d.Hx[k] : Eigen::MatrixXd::Zero(pe, b));
    }
  }
  return d;
}

// The change of stage k's Lagrangian gradient in z_k, L_k = f_k - lambda_k' c_k - mu_k' h_k.
Eigen::VectorXd stage_gradient_change(const StageData& a, const StageData& c, const Eigen::VectorXd& lambda,
                                      const Eigen::VectorXd& mu, int k) {
  const auto l = lambda.segment(k * me, me);
  const auto m = mu.segment(k * pe, pe);
  Eigen::VectorXd y(k == 0 ? b : 2 * b);
  y.head(b) = (c.G.col(k) - a.G.col(k)) - (c.Jv[k] - a.Jv[k]).transpose() * l - (c.Hv[k] - a.Hv[k]).transpose() * m;
  if (k > 0) y.tail(b) = -(c.Jx[k] - a.Jx[k]).transpose() * l - (c.Hx[k] - a.Hx[k]).transpose() * m;
  return y;
}

Eigen::VectorXd random_vector(std::mt19937& rng, int n) {
  std::normal_distribution<double> normal;
  return Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
}

// A model after `updates` random updates, so that every block is a general matrix.
solvers::StagewiseHessian trained_model(std::mt19937& rng, int updates) {
  solvers::StagewiseHessian model(kStructure);
  model.reset(1.0);
  for (int i = 0; i < updates; ++i) {
    const StageData a = random_data(rng), c = random_data(rng);
    model.update(random_vector(rng, N * b), a.G, c.G, a.J, c.J, random_vector(rng, N * me), a.H, c.H,
                 random_vector(rng, N * pe));
  }
  return model;
}

TEST(StagewiseHessian, EachStageTakesItsOwnSecantPair) {
  // Each stage's matrix after the update maps s_k to y_k (undamped), to Powell's damped y_k when s_k'y_k < 0.2
  // s_k'B_k s_k, and is left as it was when s_k'y_k <= 0. Tolerance 1e-9 relative: a few rank-two updates of O(1)
  // matrices in double precision.
  std::mt19937 rng(7);
  int undamped = 0, damped = 0, skipped = 0;
  for (int trial = 0; trial < 40; ++trial) {
    solvers::StagewiseHessian model = trained_model(rng, 3);
    const StageData a = random_data(rng), c = random_data(rng);
    const Eigen::VectorXd s = random_vector(rng, N * b), lambda = random_vector(rng, N * me),
                          mu = random_vector(rng, N * pe);
    std::vector<Eigen::MatrixXd> before;
    for (int k = 0; k < N; ++k) before.push_back(stage_matrix(model, k));
    model.update(s, a.G, c.G, a.J, c.J, lambda, a.H, c.H, mu);
    for (int k = 0; k < N; ++k) {
      const Eigen::VectorXd sk = stage_map(k) * s, yk = stage_gradient_change(a, c, lambda, mu, k);
      const Eigen::VectorXd Bs = before[k] * sk;
      const double sy = sk.dot(yk), sBs = sk.dot(Bs);
      const Eigen::MatrixXd after = stage_matrix(model, k);
      if (sy <= 0.0) {
        ++skipped;
        EXPECT_LE((after - before[k]).norm(), 1e-12 * before[k].norm()) << "stage " << k;
        continue;
      }
      Eigen::VectorXd target = yk;
      if (sy < 0.2 * sBs) {
        ++damped;
        const double theta = 0.8 * sBs / (sBs - sy);
        target = theta * yk + (1.0 - theta) * Bs;
      } else {
        ++undamped;
      }
      EXPECT_LE((after * sk - target).norm(), 1e-9 * (target.norm() + before[k].norm() * sk.norm())) << "stage " << k;
      EXPECT_LE((after - after.transpose()).norm(), 1e-12 * after.norm());
    }
  }
  // Random data reach all three cases.
  EXPECT_GT(undamped, 10);
  EXPECT_GT(damped, 5);
  EXPECT_GT(skipped, 10);
}

TEST(StagewiseHessian, AssemblesQPlusTheStageTerms) {
  // B = Q + sum_k E_k' B_k E_k with the maps built here; relative 1e-13 (sums of a few O(1) products).
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    solvers::StagewiseHessian model = trained_model(rng, 4 + trial);
    const Eigen::MatrixXd R = Eigen::MatrixXd::Random(N * b, N * b);
    const Eigen::MatrixXd Q = R.transpose() * R;
    Eigen::MatrixXd expected = Q;
    for (int k = 0; k < N; ++k) expected += stage_map(k).transpose() * stage_matrix(model, k) * stage_map(k);
    Eigen::MatrixXd B(N * b, N * b);
    model.assemble(Q, B);
    EXPECT_LE((B - expected).norm(), 1e-13 * expected.norm());
    // Positive definite, as every stage's matrix and Q are.
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(B).info(), Eigen::Success);
  }
  // The start is the dense model's B_0 = Q + mu I.
  solvers::StagewiseHessian fresh(kStructure);
  fresh.reset(0.7);
  Eigen::MatrixXd B(N * b, N * b);
  fresh.assemble(Eigen::MatrixXd::Zero(N * b, N * b), B);
  EXPECT_LE((B - 0.7 * Eigen::MatrixXd::Identity(N * b, N * b)).norm(), 1e-15);
}

TEST(StagewiseHessian, ShiftCarriesEachStageToThePlanStepBefore) {
  // The plan x' shifted one stage on is the old plan (0, x'_0, ..., x'_N-2), so the shifted model's form on x' (last
  // stage x'_N-1 = 0) is the old model's form on that plan plus the kept last stage on (v'_N-1, 0). Relative 1e-13.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    solvers::StagewiseHessian model = trained_model(rng, 5);
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(N * b, N * b);
    Eigen::MatrixXd B_old(N * b, N * b), B_new(N * b, N * b);
    model.assemble(zero, B_old);
    const Eigen::MatrixXd last = stage_matrix(model, N - 1);
    model.shift();
    model.assemble(zero, B_new);
    Eigen::VectorXd x_new = random_vector(rng, N * b);
    x_new.tail(b).setZero();
    Eigen::VectorXd x_old = Eigen::VectorXd::Zero(N * b);
    x_old.tail((N - 1) * b) = x_new.head((N - 1) * b);
    Eigen::VectorXd z_last = Eigen::VectorXd::Zero(2 * b);
    for (int j = 0; j < N; ++j) z_last.head(b) += x_new.segment(j * b, b);
    const double expected = x_old.dot(B_old * x_old) + z_last.dot(last * z_last);
    EXPECT_NEAR(x_new.dot(B_new * x_new), expected, 1e-13 * std::abs(expected) * N);
    EXPECT_LE((stage_matrix(model, N - 1) - last).norm(), 1e-15 * last.norm());
  }
}

}  // namespace
}  // namespace holotrack
