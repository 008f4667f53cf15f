// ConstrainedJacobian's levels and its O(n m) product (dA/dq_j) v: every level gives the same values as
// the full computation, and constraint_rows_derivative_times matches central differences of A(q) v and the
// stored dA/dq_j of Level::Everything, on random chains with random constraints.
#include <gtest/gtest.h>

#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using Level = manipulability::ConstrainedJacobian::Level;

struct Case {
  model::Robot robot;
  task::HolonomicConstraint constraint;
  bool position_only;
};

// m random unit displacement rows (one rotation row in full-pose cases) on a random frame b > m.
Case random_case(std::mt19937& rng) {
  std::uniform_int_distribution<int> pick_n(4, 14);
  const int n = pick_n(rng);
  model::Robot robot = test::random_chain(rng, n);
  const bool position_only = std::bernoulli_distribution(0.5)(rng);
  const int m = std::uniform_int_distribution<int>(1, position_only ? 2 : 3)(rng);
  const int b = std::uniform_int_distribution<int>(m + 1, n)(rng);
  std::normal_distribution<double> g;
  task::HolonomicConstraint c;
  c.name = "random";
  c.point = robot.point_on_frame("c", b, 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
  c.D = Eigen::MatrixXd::Zero(m, 6);
  for (int r = 0; r < m; ++r) {
    const int block = (!position_only && r == m - 1) ? 3 : 0;
    c.D.row(r).segment<3>(block) = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  }
  c.vd = task::ConstraintVelocity::zero(m);
  return {robot, c, position_only};
}

TEST(ConstrainedJacobianLevels, EveryLevelAgreesWithTheFullComputation) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < test::scaled_count(200); ++trial) {
    const Case k = random_case(rng);
    const Eigen::VectorXd q = test::random_configuration(rng, k.robot);
    kinematics::Workspace ws(k.robot);
    kinematics::compute_forward(k.robot, q, ws);
    const model::PointOnLink tip = test::tip_point(k.robot);
    manipulability::ConstrainedJacobian full(k.robot, tip, k.constraint, k.position_only);
    manipulability::ConstrainedJacobian part(k.robot, tip, k.constraint, k.position_only);
    full.compute(ws, Level::Everything);
    part.compute(ws, Level::ConstraintRows);
    EXPECT_EQ(part.constraint_rows(), full.constraint_rows());  // the same arithmetic: bit for bit
    part.compute(ws, Level::Indexes);
    EXPECT_EQ(part.w_b(), full.w_b());
    EXPECT_EQ(part.w_r(), full.w_r());
    EXPECT_EQ(part.null_basis(), full.null_basis());
    part.compute(ws, Level::Gradients);
    EXPECT_EQ(part.grad_w_b(), full.grad_w_b());
    EXPECT_EQ(part.grad_w_r(), full.grad_w_r());
    part.compute(ws, true);  // compute(kin, true) is Level::Gradients
    EXPECT_EQ(part.grad_w_r(), full.grad_w_r());
  }
}

// compute_outboard after a full computation at a configuration with the same joints 1..b: bit for bit what a
// fresh full computation at the new configuration gives (J_c, A, Z, J_b, w_b depend on joints 1..b only).
TEST(ConstrainedJacobianLevels, OutboardRecomputationAgreesWithTheFullComputation) {
  std::mt19937 rng(43);
  int compared = 0;
  for (int trial = 0; trial < test::scaled_count(200); ++trial) {
    const Case k = random_case(rng);
    const int n = k.robot.dof(), b = k.constraint.frame();
    if (b == n) continue;  // no joint after F_b
    const Eigen::VectorXd q = test::random_configuration(rng, k.robot);
    Eigen::VectorXd q2 = test::random_configuration(rng, k.robot);
    q2.head(b) = q.head(b);
    const model::PointOnLink tip = test::tip_point(k.robot);
    for (const Level level : {Level::Indexes, Level::Gradients}) {
      kinematics::Workspace ws(k.robot);
      manipulability::ConstrainedJacobian fresh(k.robot, tip, k.constraint, k.position_only);
      manipulability::ConstrainedJacobian reused(k.robot, tip, k.constraint, k.position_only);
      kinematics::compute_forward(k.robot, q, ws);
      reused.compute(ws, level);
      kinematics::compute_forward(k.robot, q2, ws);
      reused.compute_outboard(ws, level);
      fresh.compute(ws, level);
      EXPECT_EQ(reused.tip_jacobian(), fresh.tip_jacobian());
      EXPECT_EQ(reused.constraint_rows(), fresh.constraint_rows());
      EXPECT_EQ(reused.constrained_jacobian(), fresh.constrained_jacobian());
      EXPECT_EQ(reused.w_b(), fresh.w_b());
      EXPECT_EQ(reused.w_r(), fresh.w_r());
      if (level == Level::Gradients) {
        EXPECT_EQ(reused.grad_w_b(), fresh.grad_w_b());
        EXPECT_EQ(reused.grad_w_r(), fresh.grad_w_r());
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(ConstrainedJacobianLevels, RowsDerivativeTimesMatchesCentralDifferencesAndTheStoredDerivatives) {
  std::mt19937 rng(42);
  double worst_fd = 0.0;
  for (int trial = 0; trial < test::scaled_count(200); ++trial) {
    const Case k = random_case(rng);
    const int n = k.robot.dof(), b = k.constraint.frame(), m = k.constraint.rows();
    const Eigen::VectorXd q = test::random_configuration(rng, k.robot);
    const Eigen::VectorXd v = Eigen::VectorXd::Random(b);
    const model::PointOnLink tip = test::tip_point(k.robot);
    kinematics::Workspace ws(k.robot);
    manipulability::ConstrainedJacobian cj(k.robot, tip, k.constraint, k.position_only);
    manipulability::ConstrainedJacobian probe(k.robot, tip, k.constraint, k.position_only);
    kinematics::compute_forward(k.robot, q, ws);
    cj.compute(ws, Level::Everything);
    Eigen::MatrixXd got(m, n);
    cj.constraint_rows_derivative_times(ws, v, got);
    const double h = 1e-6;
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qs = q;
      qs[j] += h;
      kinematics::compute_forward(k.robot, qs, ws);
      probe.compute(ws, Level::ConstraintRows);
      const Eigen::VectorXd plus = probe.constraint_rows() * v;
      qs[j] -= 2 * h;
      kinematics::compute_forward(k.robot, qs, ws);
      probe.compute(ws, Level::ConstraintRows);
      const Eigen::VectorXd fd = (plus - probe.constraint_rows() * v) / (2 * h);
      // A is a product of unit rows, rotations and Jacobian columns of ~1 m: truncation h^2 ~ 1e-12, roundoff
      // eps / h ~ 2e-10 per entry of A v (|v| <= 1, b <= 14 terms): 1e-8 absolute.
      EXPECT_LT((got.col(j) - fd).lpNorm<Eigen::Infinity>(), 1e-8) << "dA/dq_" << j + 1;
      worst_fd = std::max(worst_fd, (got.col(j) - fd).lpNorm<Eigen::Infinity>());
      // The stored dA/dq_j (Level::Everything) times v: the same sums, rounding only.
      const Eigen::VectorXd stored = cj.constraint_rows_derivative(j) * v;
      EXPECT_LT((got.col(j) - stored).lpNorm<Eigen::Infinity>(), 1e-13 * (1.0 + stored.cwiseAbs().maxCoeff()));
    }
  }
  std::cout << "[ max err  ] (dA/dq_j) v vs central differences of A v: " << worst_fd << "\n";
}

}  // namespace
}  // namespace holotrack
