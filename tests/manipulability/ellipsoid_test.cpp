// Velocity and force ellipsoids against an explicit eigen-decomposition of J J^T.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using manipulability::Ellipsoid;

std::vector<Eigen::MatrixXd> baxter_jacobians(int count) {
  const auto robot = test::baxter_thesis();
  const auto tip = test::tip_point(robot);
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X J(6, robot.dof());
  std::mt19937 rng(41);
  std::vector<Eigen::MatrixXd> out;
  for (int c = 0; c < count; ++c) {
    kinematics::compute_forward(robot, test::random_configuration(rng, robot), ws);
    kinematics::point_jacobian(robot, ws, tip, J);
    out.emplace_back(J.topRows<3>());
    out.emplace_back(J);
  }
  return out;
}

void expect_orthonormal_sorted(const Ellipsoid& e) {
  const Eigen::Index k = e.semi_axes.size();
  ASSERT_EQ(e.directions.rows(), k);
  ASSERT_EQ(e.directions.cols(), k);
  EXPECT_LE((e.directions.transpose() * e.directions - Eigen::MatrixXd::Identity(k, k)).norm(), 1e-13);
  for (Eigen::Index i = 1; i < k; ++i) EXPECT_GE(e.semi_axes[i - 1], e.semi_axes[i]);
}

TEST(ManipulabilityEllipsoid, VelocityAxesAreSqrtEigenvaluesOfJJt) {
  for (const auto& J : baxter_jacobians(test::scaled_count(100))) {
    const Eigen::MatrixXd A = J * J.transpose();
    const Ellipsoid e = manipulability::velocity_ellipsoid(J);
    expect_orthonormal_sorted(e);
    // SelfAdjointEigenSolver sorts ascending.
    const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().reverse();
    const double scale = lambda[0];
    for (Eigen::Index i = 0; i < e.semi_axes.size(); ++i) {
      EXPECT_NEAR(e.semi_axes[i] * e.semi_axes[i], lambda[i], 1e-13 * scale);
      // Each direction is an eigenvector of J J^T with eigenvalue axis^2.
      EXPECT_LE((A * e.directions.col(i) - lambda[i] * e.directions.col(i)).norm(), 1e-13 * scale);
    }
    // The product of the semi-axes is w (eq 2.49): the ellipsoid's volume up to a constant.
    EXPECT_NEAR(e.semi_axes.prod(), manipulability::yoshikawa(J), 1e-12 * manipulability::yoshikawa(J));
  }
}

TEST(ManipulabilityEllipsoid, VelocityEllipsoidBoundsTheImageOfTheUnitBall) {
  std::mt19937 rng(42);
  std::normal_distribution<double> g;
  for (const auto& J : baxter_jacobians(10)) {
    const Ellipsoid e = manipulability::velocity_ellipsoid(J);
    for (int s = 0; s < 50; ++s) {
      Eigen::VectorXd qd = Eigen::VectorXd::NullaryExpr(J.cols(), [&] { return g(rng); });
      qd.normalize();
      const Eigen::VectorXd x = e.directions.transpose() * (J * qd);
      EXPECT_LE((x.array() / e.semi_axes.array()).matrix().squaredNorm(), 1.0 + 1e-12);
    }
    // The major axis is reached: |J v_1| = a_1 for the top right singular vector.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
    EXPECT_NEAR((J * svd.matrixV().col(0)).norm(), e.semi_axes[0], 1e-13 * e.semi_axes[0]);
  }
}

TEST(ManipulabilityEllipsoid, ForceAxesAreSqrtEigenvaluesOfTheInverse) {
  for (const auto& J : baxter_jacobians(test::scaled_count(50))) {
    const Eigen::MatrixXd A_inv = (J * J.transpose()).inverse();
    const Ellipsoid f = manipulability::force_ellipsoid(J);
    const Ellipsoid v = manipulability::velocity_ellipsoid(J);
    expect_orthonormal_sorted(f);
    const Eigen::VectorXd mu = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A_inv).eigenvalues().reverse();
    const Eigen::Index k = f.semi_axes.size();
    for (Eigen::Index i = 0; i < k; ++i) {
      EXPECT_NEAR(f.semi_axes[i] * f.semi_axes[i], mu[i], 1e-9 * mu[0]);
      EXPECT_LE((A_inv * f.directions.col(i) - mu[i] * f.directions.col(i)).norm(), 1e-9 * mu[0]);
      // Duality: the same axes, reciprocal lengths, reversed order.
      EXPECT_NEAR(f.semi_axes[i] * v.semi_axes[k - 1 - i], 1.0, 1e-14);
      EXPECT_NEAR(std::abs(f.directions.col(i).dot(v.directions.col(k - 1 - i))), 1.0, 1e-12);
    }
  }
}

TEST(ManipulabilityEllipsoid, SingularDirectionsHaveZeroVelocityAndInfiniteForceAxes) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 4);
  J(0, 0) = 2.0;
  J(1, 2) = 0.5;  // nothing moves along z
  const Ellipsoid v = manipulability::velocity_ellipsoid(J);
  EXPECT_EQ(v.semi_axes, Eigen::Vector3d(2.0, 0.5, 0.0));
  EXPECT_NEAR(std::abs(v.directions(2, 2)), 1.0, 1e-15);
  const Ellipsoid f = manipulability::force_ellipsoid(J);
  EXPECT_TRUE(std::isinf(f.semi_axes[0]));  // any force along z is resisted by the structure
  EXPECT_NEAR(std::abs(f.directions(2, 0)), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(f.semi_axes[1], 2.0);
  EXPECT_DOUBLE_EQ(f.semi_axes[2], 0.5);
  // k > n: the missing axes are 0 and the directions still a full orthonormal basis.
  const Ellipsoid tall = manipulability::velocity_ellipsoid(Eigen::MatrixXd::Random(6, 4));
  expect_orthonormal_sorted(tall);
  EXPECT_EQ(tall.semi_axes.tail(2), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace holotrack
