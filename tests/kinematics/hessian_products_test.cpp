// The Hessian products that never form the Hessian (contract_jacobian_derivatives, jacobian_derivatives_times)
// against the full kinematic Hessian (itself checked by finite differences in finite_difference_test.cpp) and
// against central differences of the Jacobian, on random chains with revolute and prismatic joints.
#include <gtest/gtest.h>

#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using kinematics::Matrix6X;

struct Draw {
  model::Robot robot;
  Eigen::VectorXd q;
  model::PointOnLink point;
};

// A random chain (4..16 joints, 30 % prismatic) and a point on a random frame 1..n.
Draw draw(std::mt19937& rng) {
  std::uniform_int_distribution<int> pick_n(4, 16);
  const int n = pick_n(rng);
  model::Robot robot = test::random_chain(rng, n, 0.3);
  std::uniform_int_distribution<int> pick_frame(1, n);
  std::normal_distribution<double> g;
  const model::PointOnLink point =
      robot.point_on_frame("p", pick_frame(rng), 0.2 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
  return {robot, test::random_configuration(rng, robot), point};
}

TEST(HessianProducts, ContractionEqualsTheFullHessianContracted) {
  std::mt19937 rng(31);
  std::normal_distribution<double> g;
  double worst = 0.0;
  for (int trial = 0; trial < test::scaled_count(300); ++trial) {
    const Draw d = draw(rng);
    const int n = d.robot.dof();
    kinematics::Workspace ws(d.robot);
    kinematics::compute_forward(d.robot, d.q, ws);
    Matrix6X J(6, n), dJ(6, n * n);
    kinematics::point_jacobian(d.robot, ws, d.point, J);
    kinematics::point_jacobian_derivatives(d.robot, ws, d.point, dJ);
    std::uniform_int_distribution<int> pick_cols(1, n);
    const int rows = trial % 2 == 0 ? 3 : 6, cols = pick_cols(rng);
    Eigen::MatrixXd X(rows, cols);
    for (int c = 0; c < cols; ++c)
      for (int r = 0; r < rows; ++r) X(r, c) = g(rng);
    Eigen::VectorXd got(n), expected(n);
    kinematics::contract_jacobian_derivatives(d.robot, J, X, got);
    for (int j = 0; j < n; ++j)
      expected[j] = X.cwiseProduct(kinematics::jacobian_derivative_block(dJ, n, j).topLeftCorner(rows, cols)).sum();
    // Same products summed in another order: roundoff ~n eps |X| |J|^2 with |J| <~ n * 0.5 m (links <= 0.3 m).
    const double scale = 1.0 + expected.cwiseAbs().maxCoeff();
    EXPECT_LT((got - expected).lpNorm<Eigen::Infinity>(), 1e-12 * scale)
        << "n = " << n << ", " << rows << " x " << cols;
    worst = std::max(worst, (got - expected).lpNorm<Eigen::Infinity>() / scale);
  }
  std::cout << "[ max err  ] contraction vs full Hessian (relative to 1 + max|g|): " << worst << "\n";
}

TEST(HessianProducts, DirectionalProductEqualsTheFullHessianAndCentralDifferences) {
  std::mt19937 rng(32);
  std::normal_distribution<double> g;
  double worst_exact = 0.0, worst_fd = 0.0;
  for (int trial = 0; trial < test::scaled_count(200); ++trial) {
    const Draw d = draw(rng);
    const int n = d.robot.dof();
    kinematics::Workspace ws(d.robot);
    kinematics::compute_forward(d.robot, d.q, ws);
    Matrix6X J(6, n), dJ(6, n * n), got(6, n), Jp(6, n), Jm(6, n);
    kinematics::point_jacobian(d.robot, ws, d.point, J);
    kinematics::point_jacobian_derivatives(d.robot, ws, d.point, dJ);
    std::uniform_int_distribution<int> pick_size(1, n);
    const int size = pick_size(rng);
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = g(rng);
    kinematics::jacobian_derivatives_times(d.robot, J, v, got);
    const double h = 1e-6;
    for (int j = 0; j < n; ++j) {
      const Eigen::Matrix<double, 6, 1> exact = kinematics::jacobian_derivative_block(dJ, n, j).leftCols(size) * v;
      Eigen::VectorXd q = d.q;
      q[j] += h;
      kinematics::compute_forward(d.robot, q, ws);
      kinematics::point_jacobian(d.robot, ws, d.point, Jp);
      q[j] -= 2 * h;
      kinematics::compute_forward(d.robot, q, ws);
      kinematics::point_jacobian(d.robot, ws, d.point, Jm);
      const Eigen::Matrix<double, 6, 1> fd = (Jp - Jm).leftCols(size) * v / (2 * h);
      const double scale = 1.0 + exact.cwiseAbs().maxCoeff();
      // Against the Hessian: rounding only. Against differences: truncation h^2 |d3 J| ~ 1e-12 and roundoff
      // eps |J v| / h ~ 1e-10 for |J v| ~ 1: 1e-8 leaves a margin of 100.
      EXPECT_LT((got.col(j) - exact).lpNorm<Eigen::Infinity>(), 1e-12 * scale);
      EXPECT_LT((got.col(j) - fd).lpNorm<Eigen::Infinity>(), 1e-8 * scale);
      worst_exact = std::max(worst_exact, (got.col(j) - exact).lpNorm<Eigen::Infinity>() / scale);
      worst_fd = std::max(worst_fd, (got.col(j) - fd).lpNorm<Eigen::Infinity>() / scale);
    }
  }
  std::cout << "[ max err  ] (dJ/dq_j) v vs full Hessian: " << worst_exact << ", vs central differences: " << worst_fd
            << "\n";
}

}  // namespace
}  // namespace holotrack
