// control::TipVolume (the QP's objective without constraints): w(S J_e) and its gradient, which comes from the
// O(n) contraction of the tip's kinematic Hessian, against two independent routes: Yoshikawa's index with the
// gradient from the full kinematic Hessian (manipulability/indexes.hpp), and central differences of w.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

#include "holotrack/control/manipulability_model.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

TEST(TipVolume, GradientAgreesWithFullHessianAndFiniteDifferences) {
  std::mt19937 rng(5);
  double max_vs_full = 0.0, max_vs_fd = 0.0;
  for (int trial = 0; trial < test::scaled_count(20); ++trial) {
    const bool baxter = trial % 2 == 0;
    const model::Robot robot = baxter ? test::baxter_thesis() : test::random_chain(rng, 5 + trial % 4, 0.2);
    const model::PointOnLink tip = test::tip_point(robot);
    const int n = robot.dof();
    for (int rows : {3, 6}) {
      if (rows > n) continue;
      control::TipVolume volume(robot, tip, rows);
      kinematics::Workspace kin(robot);
      const Eigen::VectorXd q = test::random_configuration(rng, robot);
      kinematics::compute_forward(robot, q, kin);
      const double w = volume.compute(kin, true);
      const Eigen::VectorXd grad = volume.gradient();

      // Route 1: Yoshikawa's index (QR + adjugate) with the full 6 x n^2 kinematic Hessian.
      kinematics::Matrix6X J(6, n), dJ(6, n * n);
      kinematics::point_jacobian(robot, kin, tip, J);
      kinematics::point_jacobian_derivatives(robot, kin, tip, dJ);
      Eigen::MatrixXd dJ_rows = dJ.topRows(rows);
      Eigen::VectorXd grad_full(n);
      manipulability::ManipulabilityWorkspace ws(rows, n);
      const double w_full = manipulability::yoshikawa_with_gradient(J.topRows(rows), dJ_rows, grad_full, ws);
      // Both are w = sqrt(det(J J^T)) of the same J; the gradients are exact, summed in different orders.
      EXPECT_NEAR(w, w_full, 1e-12 * std::max(1.0, w_full));
      const double scale = std::max(1.0, grad_full.lpNorm<Eigen::Infinity>());
      max_vs_full = std::max(max_vs_full, (grad - grad_full).lpNorm<Eigen::Infinity>() / scale);

      // Route 2: central differences of w (h = 1e-6: truncation ~1e-12, rounding ~1e-10 relative).
      Eigen::VectorXd qh = q;
      for (int j = 0; j < n; ++j) {
        const double h = 1e-6;
        qh[j] = q[j] + h;
        kinematics::compute_forward(robot, qh, kin);
        const double wp = volume.compute(kin, false);
        qh[j] = q[j] - h;
        kinematics::compute_forward(robot, qh, kin);
        const double wm = volume.compute(kin, false);
        qh[j] = q[j];
        max_vs_fd = std::max(max_vs_fd, std::abs((wp - wm) / (2 * h) - grad[j]) / scale);
      }
    }
  }
  std::cout << "[ max err  ] TipVolume gradient vs full-Hessian route " << max_vs_full << ", vs central differences "
            << max_vs_fd << " (relative)\n";
  EXPECT_LT(max_vs_full, 1e-12);
  EXPECT_LT(max_vs_fd, 1e-8);
}

}  // namespace
}  // namespace holotrack
