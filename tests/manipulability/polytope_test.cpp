// Manipulability polytope volume (eqs 2.52-2.54) by Qhull against closed forms.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using manipulability::velocity_polytope_volume;

// A zonotope sum_i [0, 1] g_i in R^k has volume sum over k-subsets S of |det(G_S)| (McMullen;
// Shephard 1974). Here g_i = J_i (qd_max_i - qd_min_i). Independent of any hull computation.
double zonotope_volume(const Eigen::MatrixXd& G) {
  const int k = static_cast<int>(G.rows()), n = static_cast<int>(G.cols());
  double volume = 0.0;
  std::vector<int> pick(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) pick[static_cast<std::size_t>(i)] = i;
  while (true) {
    Eigen::MatrixXd S(k, k);
    for (int i = 0; i < k; ++i) S.col(i) = G.col(pick[static_cast<std::size_t>(i)]);
    volume += std::abs(S.determinant());
    int i = k - 1;  // next k-subset in lexicographic order
    while (i >= 0 && pick[static_cast<std::size_t>(i)] == n - k + i) --i;
    if (i < 0) break;
    ++pick[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < k; ++j) pick[static_cast<std::size_t>(j)] = pick[static_cast<std::size_t>(j - 1)] + 1;
  }
  return volume;
}

Eigen::VectorXd random_limits(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0.3, 2.5);
  return Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
}

TEST(ManipulabilityPolytope, IdentityIsTheBox) {
  std::mt19937 rng(61);
  for (int k = 2; k <= 6; ++k) {
    const Eigen::VectorXd v = random_limits(rng, k);
    EXPECT_NEAR(velocity_polytope_volume(Eigen::MatrixXd::Identity(k, k), v), (2.0 * v).prod(),
                1e-12 * (2.0 * v).prod())
        << "k = " << k;
    // Identity-like k x n: the extra joints map to 0 and add nothing.
    Eigen::MatrixXd I = Eigen::MatrixXd::Zero(k, k + 2);
    I.leftCols(k).setIdentity();
    const Eigen::VectorXd w = random_limits(rng, k + 2);
    EXPECT_NEAR(velocity_polytope_volume(I, w), (2.0 * w.head(k)).prod(), 1e-12 * (2.0 * w.head(k)).prod());
  }
}

TEST(ManipulabilityPolytope, SquareInvertibleScalesByDeterminant) {
  std::mt19937 rng(62);
  std::normal_distribution<double> g;
  for (int k = 2; k <= 6; ++k) {
    const Eigen::MatrixXd J = Eigen::MatrixXd::NullaryExpr(k, k, [&] { return g(rng); });
    const Eigen::VectorXd v = random_limits(rng, k);
    const double expected = std::abs(J.determinant()) * (2.0 * v).prod();
    EXPECT_NEAR(velocity_polytope_volume(J, v), expected, 1e-10 * expected) << "k = " << k;
    // Asymmetric limits: a translated box, the same volume.
    const Eigen::VectorXd lo = -0.3 * v, hi = 1.7 * v;
    EXPECT_NEAR(velocity_polytope_volume(J, lo, hi), expected, 1e-10 * expected);
  }
}

TEST(ManipulabilityPolytope, ProjectionsMatchTheZonotopeFormula) {
  std::mt19937 rng(63);
  std::normal_distribution<double> g;
  for (const auto& [k, n] : {std::pair{2, 3}, {3, 4}, {2, 7}, {3, 6}, {4, 7}, {5, 8}}) {
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::MatrixXd J = Eigen::MatrixXd::NullaryExpr(k, n, [&] { return g(rng); });
      const Eigen::VectorXd v = random_limits(rng, n);
      const double expected = zonotope_volume(J * (2.0 * v).asDiagonal());
      EXPECT_NEAR(velocity_polytope_volume(J, v), expected, 1e-9 * expected) << k << " x " << n;
    }
  }
}

TEST(ManipulabilityPolytope, BaxterTipPositionAndPose) {
  // Baxter's tip at random configurations with its Table 4.1 velocity limits: 128 vertices.
  const auto robot = test::baxter_thesis();
  const auto tip = test::tip_point(robot);
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X J(6, robot.dof());
  const Eigen::VectorXd v = robot.limits().velocity_max;
  std::mt19937 rng(64);
  for (int c = 0; c < 5; ++c) {
    kinematics::compute_forward(robot, test::random_configuration(rng, robot), ws);
    kinematics::point_jacobian(robot, ws, tip, J);
    for (const int k : {3, 6}) {
      const Eigen::MatrixXd Jk = J.topRows(k);
      const double expected = zonotope_volume(Jk * (2.0 * v).asDiagonal());
      EXPECT_NEAR(velocity_polytope_volume(Jk, v), expected, 1e-9 * expected) << "rows " << k;
    }
  }
}

TEST(ManipulabilityPolytope, VerticesFollowEq252Order) {
  Eigen::MatrixXd J(2, 3);
  J << 1.0, 2.0, 3.0, -1.0, 0.5, 0.0;
  const Eigen::Vector3d lo(-1.0, -2.0, -3.0), hi(1.0, 2.0, 4.0);
  const Eigen::MatrixXd V = manipulability::velocity_polytope_vertices(J, lo, hi);
  ASSERT_EQ(V.cols(), 8);  // 2^n, not 2n
  EXPECT_EQ(V.col(0), J * lo);
  EXPECT_EQ(V.col(1), J * Eigen::Vector3d(lo[0], lo[1], hi[2]));  // eq 2.52's second row
  EXPECT_EQ(V.col(4), J * Eigen::Vector3d(hi[0], lo[1], lo[2]));
  EXPECT_EQ(V.col(7), J * hi);
}

TEST(ManipulabilityPolytope, FlatPolytopeHasZeroVolume) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(3, 5);
  J.row(2) = J.row(0) - 2.0 * J.row(1);  // rank 2 in 3 task dimensions
  EXPECT_EQ(velocity_polytope_volume(J, Eigen::VectorXd::Ones(5)), 0.0);
  // A joint with no velocity range contributes nothing; three joints pinned leave rank 2.
  const Eigen::MatrixXd K = Eigen::MatrixXd::Random(3, 5);
  Eigen::VectorXd lo = -Eigen::VectorXd::Ones(5), hi = Eigen::VectorXd::Ones(5);
  lo.head(3).setZero();
  hi.head(3).setZero();
  EXPECT_EQ(velocity_polytope_volume(K, lo, hi), 0.0);
}

TEST(ManipulabilityPolytope, RejectsBadInputs) {
  EXPECT_THROW(velocity_polytope_volume(Eigen::MatrixXd::Random(1, 3), Eigen::VectorXd::Ones(3)), Error);
  EXPECT_THROW(velocity_polytope_volume(Eigen::MatrixXd::Random(7, 8), Eigen::VectorXd::Ones(8)), Error);
  EXPECT_THROW(velocity_polytope_volume(Eigen::MatrixXd::Random(3, 21), Eigen::VectorXd::Ones(21)), Error);
  EXPECT_THROW(velocity_polytope_volume(Eigen::MatrixXd::Random(3, 4), Eigen::VectorXd::Ones(3)), Error);
  EXPECT_THROW(
      velocity_polytope_volume(Eigen::MatrixXd::Random(3, 4), Eigen::VectorXd::Ones(4), -Eigen::VectorXd::Ones(4)),
      Error);
}

}  // namespace
}  // namespace holotrack
