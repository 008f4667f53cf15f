// The analytic gradients of w (eq 2.49) and w^2 (eq 2.50) against central finite differences, on
// Baxter and on random chains of 3 to 50 joints (mixed axes, prismatic joints included).
//
// Error analysis of the reference. The 5-point central difference
//   fd = (w(q - 2h) - 8 w(q - h) + 8 w(q + h) - w(q + 2h)) / (12 h)
// has truncation error (h^4 / 30) |w^(5)| and rounding error ~ 1.5 c eps |w| / h, where c eps
// (c ~ 5-10 measured, up to 50 joints) is the relative accuracy of w itself. With h = 1e-5 (rad or
// m) rounding is ~ 1e-10 |w| and truncation ~ 3e-22 |w^(5)|, negligible unless w^(5), which grows
// like 1 / sigma_min^4, is huge. The plain 3-point difference with the same h has truncation
// (h^2 / 6) |w'''| ~ 2e-11 |w'''|; measured on 5000 Baxter draws it reaches 1e-5 relative at
// cond(J) ~ 700 (pose rows), so the 5-point stencil is used. Larger h (1e-4, 1e-3) fails near
// cond 1e3-1e4 from truncation; smaller h only adds rounding.
// Each component is compared relative to max(|fd|, |analytic|, floor), floor = 1e-2 max(|g|_inf,
// |w| / (1 rad or m)): components of at least 1% of the gradient's scale are held to 1e-6 relative;
// smaller ones (e.g. joint 1, whose rotation about the vertical leaves w unchanged: analytic ~1e-17,
// fd = rounding noise ~1e-11) are held to 1e-8 of the scale, which covers the rounding term
// ~1e-10 |w| with a margin of ~100 and is still far below any real mistake (an O(|g|) error).
// Draws with cond(J) > 1e4 (very near a singularity, where w^(5) explodes) are counted, not
// compared; the test requires them to stay below 2% of the draws (measured: 0.06% for Baxter pose
// rows, 0 for position rows, ~0.5% for random chains, mostly structurally singular ones).
// Measured worst relative errors (cond <= 1e4): 1e-7 (Baxter pose, 1000 draws), 3e-7 (30,000 draws),
// 4e-8 (Baxter position, random chains): a margin of 3-10 below the 1e-6 tolerance.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using manipulability::JacobianRows;

constexpr double kStep = 1e-5;
constexpr double kRelTol = 1e-6;
constexpr double kMaxCondition = 1e4;

struct FdStats {
  int configurations = 0;
  int near_singular = 0;
  double worst = 0.0;
};

double condition(const Eigen::MatrixXd& J) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
  return s[s.size() - 1] > 0.0 ? s[0] / s[s.size() - 1] : INFINITY;
}

// Compares the analytic gradient of w (squared = false) or w^2 at q with central differences.
void check_at(const model::Robot& robot, const model::PointOnLink& point, JacobianRows rows, bool squared,
              const Eigen::VectorXd& q, FdStats& stats) {
  const int n = robot.dof(), k = manipulability::row_count(rows);
  kinematics::Workspace kin(robot);
  manipulability::ManipulabilityWorkspace ws(k, n);
  Eigen::VectorXd grad(n), none;
  double value = manipulability::point_manipulability(robot, q, kin, point, rows, grad, ws);
  if (squared) {  // the w^2 path on the same Jacobian blocks
    kinematics::point_jacobian_derivatives(robot, kin, point, ws.jacobian_derivatives);
    const kinematics::Matrix6X J = ws.jacobian, dJ = ws.jacobian_derivatives;
    value = manipulability::yoshikawa_squared_with_gradient(J.topRows(k), dJ.topRows(k), grad, ws);
  }
  const auto f = [&](const Eigen::VectorXd& qq) {
    const double w = manipulability::point_manipulability(robot, qq, kin, point, rows, none, ws);
    return squared ? w * w : w;
  };
  ASSERT_TRUE(std::isfinite(value));
  ASSERT_TRUE(grad.allFinite());
  ++stats.configurations;
  if (k <= n && condition(ws.jacobian.topRows(k)) > kMaxCondition) {
    ++stats.near_singular;
    return;
  }
  Eigen::VectorXd fd(n);
  const double h = kStep;
  for (int j = 0; j < n; ++j) {
    const auto at = [&](double dq) {
      Eigen::VectorXd qq = q;
      qq[j] += dq;
      return f(qq);
    };
    fd[j] = (at(-2 * h) - 8.0 * at(-h) + 8.0 * at(h) - at(2 * h)) / (12.0 * h);  // 5-point central
  }
  const double floor = 1e-2 * std::max(grad.cwiseAbs().maxCoeff(), std::abs(value));  // per rad or m
  for (int j = 0; j < n; ++j) {
    const double rel = std::abs(fd[j] - grad[j]) / std::max({std::abs(fd[j]), std::abs(grad[j]), floor});
    stats.worst = std::max(stats.worst, rel);
    ASSERT_LE(rel, kRelTol) << robot.name() << " " << manipulability::to_string(rows) << (squared ? " w^2" : " w")
                            << " joint " << j << ": analytic " << grad[j] << ", fd " << fd[j]
                            << "\nq = " << q.transpose();
  }
}

void report(const FdStats& s) {
  // 2 % of the draws; at least 5 so that a reduced sample (HOLOTRACK_TEST_SCALE < 1, the sanitizer step) is not
  // failed by the noise of a small count.
  EXPECT_LE(s.near_singular, std::max(5, s.configurations / 50)) << "too many near-singular draws";
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(s.worst));
  ::testing::Test::RecordProperty("near_singular", s.near_singular);
}

TEST(ManipulabilityGradient, BaxterTipPositionAndPoseMatchFiniteDifferences) {
  const auto robot = test::baxter_thesis();
  const auto tip = test::tip_point(robot);
  std::mt19937 rng(21);
  FdStats position, pose;
  const int count = test::scaled_count(1000);
  for (int c = 0; c < count; ++c) {
    const Eigen::VectorXd q = test::random_configuration(rng, robot);
    check_at(robot, tip, JacobianRows::Position, false, q, position);
    check_at(robot, tip, JacobianRows::Pose, false, q, pose);
    if (HasFatalFailure()) return;
  }
  report(position);
  report(pose);
  std::printf("baxter fd: position worst %.2e (%d near-singular), pose worst %.2e (%d near-singular)\n", position.worst,
              position.near_singular, pose.worst, pose.near_singular);
}

TEST(ManipulabilityGradient, RandomChains3To50JointsMatchFiniteDifferences) {
  std::mt19937 rng(22);
  FdStats stats;
  const int chains = test::scaled_count(96);
  int configurations = 0;
  for (int c = 0; c < chains; ++c) {
    const int n = 3 + c % 48;
    const auto robot = test::random_chain(rng, n, 0.25);
    const auto tip = test::tip_point(robot);
    for (int s = 0; s < 11; ++s, ++configurations) {
      const Eigen::VectorXd q = test::random_configuration(rng, robot);
      // Pose rows for n >= 6; below, w is identically 0 (checked in the singular tests).
      check_at(robot, tip, s % 2 == 0 || n < 6 ? JacobianRows::Position : JacobianRows::Pose, false, q, stats);
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GE(configurations, test::scaled_count(1000));
  report(stats);
  std::printf("random chains fd: worst %.2e over %d configurations (%d near-singular)\n", stats.worst,
              stats.configurations, stats.near_singular);
}

TEST(ManipulabilityGradient, SquaredMatchesFiniteDifferences) {
  std::mt19937 rng(23);
  FdStats stats;
  const auto baxter = test::baxter_thesis();
  for (int c = 0; c < test::scaled_count(200); ++c)
    check_at(baxter, test::tip_point(baxter), c % 2 ? JacobianRows::Position : JacobianRows::Pose, true,
             test::random_configuration(rng, baxter), stats);
  for (int c = 0; c < test::scaled_count(40); ++c) {
    const auto robot = test::random_chain(rng, 3 + c);
    check_at(robot, test::tip_point(robot), JacobianRows::Position, true, test::random_configuration(rng, robot),
             stats);
  }
  report(stats);
}

// G = w (J J^T)^-1 J = sum_i (prod_{l != i} sigma_l) u_i v_i^T: the SVD form of the gradient weights,
// which needs no inverse. grad_j = <G, dJ_j>.
Eigen::VectorXd svd_gradient(const Eigen::MatrixXd& J, const Eigen::MatrixXd& dJ) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(J.rows(), J.cols());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    double others = 1.0;
    for (Eigen::Index l = 0; l < s.size(); ++l)
      if (l != i) others *= s[l];
    G += others * svd.matrixU().col(i) * svd.matrixV().col(i).transpose();
  }
  const Eigen::Index n = J.cols();
  Eigen::VectorXd g(n);
  for (Eigen::Index j = 0; j < n; ++j) g[j] = G.cwiseProduct(dJ.middleCols(j * n, n)).sum();
  return g;
}

TEST(ManipulabilityGradient, FiniteAndExactNearAndAtSingularities) {
  // J(t) = U diag(2, 3, t) V^T, with arbitrary dJ blocks: the gradient is the SVD form for t > 0,
  // stays bounded (|g_j| <= 6 |dJ_j|) as t -> 0, and is finite at t = 0.
  std::mt19937 rng(24);
  std::normal_distribution<double> g;
  const auto random = [&](int r, int c) { return Eigen::MatrixXd::NullaryExpr(r, c, [&] { return g(rng); }).eval(); };
  const int k = 3, n = 7;
  const Eigen::MatrixXd U = random(k, k).householderQr().householderQ();
  const Eigen::MatrixXd V = random(n, n).householderQr().householderQ();
  const Eigen::MatrixXd dJ = random(k, n * n);
  manipulability::ManipulabilityWorkspace ws(k, n);
  Eigen::VectorXd grad(n), grad2(n);
  for (double t : {1e-1, 1e-4, 1e-8, 1e-12, 1e-16, 0.0}) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(k, n);
    S.diagonal() << 2.0, 3.0, t;
    const Eigen::MatrixXd J = U * S * V.transpose();
    const double w = manipulability::yoshikawa_with_gradient(J, dJ, grad, ws);
    ASSERT_TRUE(grad.allFinite()) << "t = " << t;
    for (int j = 0; j < n; ++j) EXPECT_LE(std::abs(grad[j]), 6.0 * dJ.middleCols(j * n, n).norm() * (1 + 1e-12));
    if (t >= 1e-12) {
      EXPECT_NEAR(w, 6.0 * t, 1e-14 * 6.0 + 1e-12 * 6.0 * t) << "t = " << t;
      // The weight on the small direction is sigma1 sigma2 = 6 (order 1) whatever t: no blow-up. The
      // gradient is as sensitive as v_min, whose coupling to null(J) has gap sigma_min = t: relative
      // accuracy ~ eps cond(J) for any method (the SVD reference included), cond = 3 / t.
      EXPECT_LE((grad - svd_gradient(J, dJ)).norm(), 100.0 * 2.2e-16 * (3.0 / t) * grad.norm()) << "t = " << t;
    }
    // w^2: the gradient 2 w dw/dq tends to 0 with w.
    const double w2 = manipulability::yoshikawa_squared_with_gradient(J, dJ, grad2, ws);
    EXPECT_NEAR(w2, w * w, 1e-15);
    EXPECT_LE(grad2.norm(), 2.0 * w * grad.norm() * (1.0 + 1e-12));
  }
  // Rank <= k - 2: every product of k - 1 singular values contains a zero, the gradient is 0.
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(k, n);
  S(0, 0) = 2.0;
  EXPECT_EQ(manipulability::yoshikawa_with_gradient(U * S * V.transpose(), dJ, grad, ws), 0.0);
  EXPECT_LE(grad.norm(), 1e-14 * dJ.norm());
  // k > n: w is identically 0 and so is its gradient.
  manipulability::ManipulabilityWorkspace wide(6, 4);
  Eigen::VectorXd g4(4);
  EXPECT_EQ(manipulability::yoshikawa_with_gradient(random(6, 4), random(6, 16), g4, wide), 0.0);
  EXPECT_EQ(g4.norm(), 0.0);
}

TEST(ManipulabilityGradient, SingularRobotConfigurationsGiveFiniteGradients) {
  // Baxter stretched (q = 0 has the elbow and wrist straight), and a planar chain whose position
  // Jacobian has a zero row: w = 0, gradient finite; w^2 gradient exactly 0.
  const auto robot = test::baxter_thesis();
  kinematics::Workspace kin(robot);
  manipulability::ManipulabilityWorkspace ws(6, robot.dof());
  Eigen::VectorXd grad(robot.dof());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.dof());
  const double w =
      manipulability::point_manipulability(robot, q, kin, test::tip_point(robot), JacobianRows::Pose, grad, ws);
  EXPECT_TRUE(std::isfinite(w));
  EXPECT_TRUE(grad.allFinite());

  std::vector<model::Joint> joints(4);
  std::vector<model::LinkPlacement> links{{"l0", 0, Eigen::Isometry3d::Identity()}};
  for (int i = 0; i < 4; ++i) {
    joints[static_cast<std::size_t>(i)].name = "j" + std::to_string(i);
    joints[static_cast<std::size_t>(i)].parent_T_joint.translation() = Eigen::Vector3d(i == 0 ? 0.0 : 0.3, 0.0, 0.0);
    links.push_back({"l" + std::to_string(i + 1), i + 1, Eigen::Isometry3d::Identity()});
  }
  links.push_back({"tool", 4, Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.0, 0.0))});
  model::JointLimits limits{Eigen::VectorXd::Constant(4, -3.0), Eigen::VectorXd::Constant(4, 3.0),
                            Eigen::VectorXd::Constant(4, 1.0)};
  const model::Robot planar("planar", joints, links, limits);
  kinematics::Workspace pk(planar);
  manipulability::ManipulabilityWorkspace pws(3, 4);
  Eigen::VectorXd pg(4);
  Eigen::Vector4d pq(0.3, -0.7, 1.1, 0.4);
  EXPECT_EQ(
      manipulability::point_manipulability(planar, pq, pk, test::tip_point(planar), JacobianRows::Position, pg, pws),
      0.0);
  EXPECT_TRUE(pg.allFinite());
  kinematics::point_jacobian_derivatives(planar, pk, test::tip_point(planar), pws.jacobian_derivatives);
  const kinematics::Matrix6X J = pws.jacobian, dJ = pws.jacobian_derivatives;
  EXPECT_EQ(manipulability::yoshikawa_squared_with_gradient(J.topRows(3), dJ.topRows(3), pg, pws), 0.0);
  EXPECT_EQ(pg.norm(), 0.0);
}

TEST(ManipulabilityGradient, SizeMismatchIsLoudNotUndefined) {
  manipulability::ManipulabilityWorkspace ws(3, 4);
  Eigen::VectorXd grad(4);
  EXPECT_TRUE(std::isnan(manipulability::yoshikawa_with_gradient(Eigen::MatrixXd::Random(3, 4),
                                                                 Eigen::MatrixXd::Random(3, 15), grad, ws)));
  EXPECT_TRUE(grad.array().isNaN().all());
}

}  // namespace
}  // namespace holotrack
