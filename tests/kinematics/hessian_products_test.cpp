// The O(n) Hessian products (contract_jacobian_derivatives, jacobian_derivatives_times) against the explicit
// kinematic Hessian of point_jacobian_derivatives (itself checked against finite differences).
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

TEST(HessianProducts, MatchTheExplicitHessian) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> size(3, 40);
  const model::Robot baxter = test::baxter_thesis();
  double worst = 0.0;
  for (int c = 0; c < test::scaled_count(300); ++c) {
    const model::Robot robot = c % 3 == 0 ? baxter : test::random_chain(rng, size(rng));
    const int n = robot.dof();
    const model::PointOnLink point =
        c % 2 ? test::tip_point(robot)
              : robot.point_on_frame("p", std::uniform_int_distribution<int>(0, n)(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)));
    kinematics::Workspace ws(robot);
    kinematics::compute_forward(robot, test::random_configuration(rng, robot), ws);
    kinematics::Matrix6X J(6, n), dJ(6, n * n), times(6, n);
    kinematics::point_jacobian(robot, ws, point, J);
    kinematics::point_jacobian_derivatives(robot, ws, point, dJ);
    const int cols = std::uniform_int_distribution<int>(1, n)(rng);
    for (const int rows : {3, 6}) {
      Eigen::MatrixXd X(rows, cols);
      for (Eigen::Index k = 0; k < X.size(); ++k) X.data()[k] = u(rng);
      Eigen::VectorXd g(n);
      kinematics::contract_jacobian_derivatives(robot, J, X, g);
      for (int j = 0; j < n; ++j) {
        const auto block = kinematics::jacobian_derivative_block(dJ, n, j);
        const double expected = (block.topLeftCorner(rows, cols).array() * X.array()).sum();
        const double err = std::abs(g[j] - expected) / std::max(1.0, std::abs(expected));
        worst = std::max(worst, err);
        ASSERT_LT(err, 1e-12) << robot.name() << " rows " << rows << " j " << j;
      }
    }
    Eigen::VectorXd v(cols);
    for (int k = 0; k < cols; ++k) v[k] = u(rng);
    kinematics::jacobian_derivatives_times(robot, J, v, times);
    for (int j = 0; j < n; ++j) {
      const Eigen::Matrix<double, 6, 1> expected = kinematics::jacobian_derivative_block(dJ, n, j).leftCols(cols) * v;
      const double err = (times.col(j) - expected).cwiseAbs().maxCoeff() / std::max(1.0, expected.cwiseAbs().maxCoeff());
      worst = std::max(worst, err);
      ASSERT_LT(err, 1e-12) << robot.name() << " j " << j;
    }
  }
  std::cout << "[ max err  ] Hessian products vs explicit Hessian: " << worst << "\n";
}

}  // namespace
}  // namespace holotrack
