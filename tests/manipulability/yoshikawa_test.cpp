// w (eq 2.49) and w^2 (eq 2.50) against an independent computation: the product of the singular
// values from Eigen::JacobiSVD, and closed forms.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using manipulability::yoshikawa;
using manipulability::yoshikawa_squared;
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct SvdReference {
  double w = 0.0;
  double condition = 0.0;
};
SvdReference svd_reference(const Eigen::MatrixXd& J) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
  return {s.prod(), s[0] / s[s.size() - 1]};
}

// Both computations are backward stable: each sigma_i carries an absolute error ~ c eps sigma_max,
// so the product carries a relative error ~ c k eps cond(J). c = 16 covers both sides.
void expect_matches_svd(const Eigen::MatrixXd& J, double& worst) {
  const SvdReference ref = svd_reference(J);
  const double w = yoshikawa(J);
  const double scale = 16.0 * static_cast<double>(J.rows()) * kEps * ref.condition;
  const double rel = std::abs(w - ref.w) / ref.w;
  worst = std::max(worst, rel / scale);
  ASSERT_LE(rel, scale) << "J =\n" << J;
  EXPECT_NEAR(yoshikawa_squared(J), ref.w * ref.w, 2.0 * scale * ref.w * ref.w);
}

TEST(ManipulabilityYoshikawa, MatchesSingularValueProductOnBaxter) {
  const auto robot = test::baxter_thesis();
  const auto tip = test::tip_point(robot);
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X J(6, robot.dof());
  std::mt19937 rng(11);
  double worst = 0.0;
  const int count = test::scaled_count(1000);
  for (int c = 0; c < count; ++c) {
    kinematics::compute_forward(robot, test::random_configuration(rng, robot), ws);
    kinematics::point_jacobian(robot, ws, tip, J);
    expect_matches_svd(J.topRows<3>(), worst);
    expect_matches_svd(J, worst);
  }
  RecordProperty("worst_error_over_bound", std::to_string(worst));
}

TEST(ManipulabilityYoshikawa, MatchesSingularValueProductOnRandomChains) {
  std::mt19937 rng(12);
  double worst = 0.0;
  const int chains = test::scaled_count(96);
  for (int c = 0; c < chains; ++c) {
    const int n = 3 + c % 48;
    const auto robot = test::random_chain(rng, n);
    const auto tip = test::tip_point(robot);
    kinematics::Workspace ws(robot);
    kinematics::Matrix6X J(6, n);
    for (int s = 0; s < 5; ++s) {
      kinematics::compute_forward(robot, test::random_configuration(rng, robot), ws);
      kinematics::point_jacobian(robot, ws, tip, J);
      expect_matches_svd(J.topRows<3>(), worst);
      if (n >= 6) expect_matches_svd(J, worst);
    }
  }
  RecordProperty("worst_error_over_bound", std::to_string(worst));
}

TEST(ManipulabilityYoshikawa, ClosedForms) {
  // Diagonal and orthogonally transformed: w = prod |d_i| whatever the orthogonal factors.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3, 5);
  D.diagonal() << 2.0, -0.5, 3.0;
  EXPECT_NEAR(yoshikawa(D), 3.0, 1e-15);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  const auto random = [&](int r, int c) { return Eigen::MatrixXd::NullaryExpr(r, c, [&] { return g(rng); }).eval(); };
  const Eigen::MatrixXd U = random(3, 3).householderQr().householderQ();
  const Eigen::MatrixXd V = random(5, 5).householderQr().householderQ();
  EXPECT_NEAR(yoshikawa(U * D * V), 3.0, 1e-14);
  // Square: w = |det J|; 2 x 2 by hand.
  Eigen::MatrixXd A(2, 2);
  A << 1.0, 2.0, 3.0, 4.0;
  EXPECT_NEAR(yoshikawa(A), 2.0, 1e-14);  // cond(A) ~ 15: a few ulp
  // 1 x n: w = |J|.
  Eigen::MatrixXd row(1, 3);
  row << 3.0, 0.0, -4.0;
  EXPECT_NEAR(yoshikawa(row), 5.0, 1e-15);
  // Scaling a k x n matrix by c scales w by |c|^k.
  const Eigen::MatrixXd J = random(4, 7);
  EXPECT_NEAR(yoshikawa(-2.0 * J), 16.0 * yoshikawa(J), 1e-12 * yoshikawa(J));
  // w^2 = det(J J^T) (eq 2.50) on a well-conditioned matrix.
  EXPECT_NEAR(yoshikawa_squared(J), (J * J.transpose()).determinant(), 1e-12 * yoshikawa_squared(J));
}

TEST(ManipulabilityYoshikawa, RankDeficientIsZeroAndNeverNaN) {
  Eigen::MatrixXd J(3, 6);
  J.setRandom();
  J.row(2).setZero();  // a lost direction
  EXPECT_EQ(yoshikawa(J), 0.0);
  J.row(2) = 2.0 * J.row(0) - 0.5 * J.row(1);  // dependent rows, not exactly representable
  EXPECT_EQ(yoshikawa(J), 0.0);
  EXPECT_EQ(yoshikawa(Eigen::MatrixXd::Zero(3, 7)), 0.0);
  EXPECT_EQ(yoshikawa(Eigen::MatrixXd::Random(6, 4)), 0.0);  // k > n
  EXPECT_EQ(yoshikawa_squared(Eigen::MatrixXd::Random(6, 4)), 0.0);
  // Approaching the singularity with J = diag(2, 3, t): w = 6 t exactly while t is above the rounding
  // level n eps |J|_F (~3e-15 here), and exactly 0 below it; never NaN.
  for (double t : {1e-3, 1e-8, 1e-12, 1e-16, 1e-300, 0.0}) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(3, 4);
    S.diagonal() << 2.0, 3.0, t;
    const double w = yoshikawa(S);
    EXPECT_FALSE(std::isnan(w));
    EXPECT_DOUBLE_EQ(w, t > 1e-14 ? 6.0 * t : 0.0) << "t = " << t;
  }
}

TEST(ManipulabilityYoshikawa, WorkspaceOverloadMatchesAndResizes) {
  manipulability::ManipulabilityWorkspace ws(3, 7);
  const Eigen::MatrixXd J = Eigen::MatrixXd::Random(3, 7), K = Eigen::MatrixXd::Random(5, 9);
  EXPECT_EQ(yoshikawa(J, ws), yoshikawa(J));
  EXPECT_EQ(yoshikawa(K, ws), yoshikawa(K));  // resized to 5 x 9
  EXPECT_EQ(ws.rows(), 5);
  EXPECT_EQ(ws.dof(), 9);
}

}  // namespace
}  // namespace holotrack
