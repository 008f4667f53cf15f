// Extended manipulability with joint-limit penalties (eqs 2.62-2.66).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using manipulability::joint_limit_penalties;
using manipulability::joint_limit_potential;
using manipulability::joint_limit_potential_gradient;

// Eq 2.62 exactly as printed: (q - q-)^2 where the derivative of P has (q+ - q-)^2.
double h_as_printed(double q, double lo, double hi) {
  return (q - lo) * (q - lo) * (2.0 * q - hi - lo) / (4.0 * (hi - q) * (hi - q) * (q - lo) * (q - lo));
}

TEST(ManipulabilityExtended, GradientIsTheDerivativeOfThePotential) {
  // P = (q+ - q-)^2 / (4 (q+ - q)(q - q-)); central differences with h = 1e-6 of the range: truncation
  // (h^2/6) P''' and rounding eps P / h stay below 1e-7 relative while q is >= 1% of the range from
  // a limit (P''' ~ 1 / distance^4 there).
  std::mt19937 rng(81);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < test::scaled_count(2000); ++c) {
    const double lo = -3.0 * u(rng), hi = lo + 0.1 + 5.0 * u(rng), range = hi - lo;
    const double q = lo + range * (0.01 + 0.98 * u(rng));
    const double step = 1e-6 * range;
    const double fd = (joint_limit_potential(q + step, lo, hi) - joint_limit_potential(q - step, lo, hi)) / (2 * step);
    const double h = joint_limit_potential_gradient(q, lo, hi);
    ASSERT_NEAR(h, fd, 1e-6 * std::max(std::abs(fd), 1.0 / range)) << lo << " " << hi << " " << q;
  }
  // The printed numerator is not the derivative: at q- = -1, q+ = 1, q = -0.9 the derivative of P is
  // -49.86 / rad, the printed formula gives -0.1247 / rad (no blow-up at the lower limit).
  const double fd =
      (joint_limit_potential(-0.9 + 1e-7, -1.0, 1.0) - joint_limit_potential(-0.9 - 1e-7, -1.0, 1.0)) / 2e-7;
  EXPECT_NEAR(joint_limit_potential_gradient(-0.9, -1.0, 1.0), -49.8615, 1e-4);
  EXPECT_NEAR(fd, -49.8615, 1e-4);
  EXPECT_NEAR(h_as_printed(-0.9, -1.0, 1.0), -0.124654, 1e-6);
  // Near the upper limit the two agree only because (q - q-) ~ (q+ - q-) there.
  EXPECT_NEAR(h_as_printed(0.9, -1.0, 1.0) / joint_limit_potential_gradient(0.9, -1.0, 1.0), 0.9025, 1e-12);
  EXPECT_EQ(joint_limit_potential(0.0, -1.0, 1.0), 1.0);  // minimum 1 at mid-range
  EXPECT_EQ(joint_limit_potential_gradient(0.0, -1.0, 1.0), 0.0);
}

TEST(ManipulabilityExtended, PenaltiesFollowEqs263And264) {
  const double lo = -1.0, hi = 2.0;
  // Nearer the upper limit: moving up is penalized, moving down is free.
  auto p = joint_limit_penalties(1.8, lo, hi);
  EXPECT_EQ(p.negative, 1.0);
  EXPECT_NEAR(p.positive, 1.0 / std::sqrt(1.0 + std::abs(joint_limit_potential_gradient(1.8, lo, hi))), 1e-15);
  EXPECT_LT(p.positive, 0.25);  // h = 18.65 / rad: p = 0.2256
  // Nearer the lower limit: the mirror image.
  p = joint_limit_penalties(-0.8, lo, hi);
  EXPECT_EQ(p.positive, 1.0);
  EXPECT_LT(p.negative, 0.25);
  // Mid-range: h = 0, no penalty.
  p = joint_limit_penalties(0.5, lo, hi);
  EXPECT_EQ(p.negative, 1.0);
  EXPECT_EQ(p.positive, 1.0);
  // At and beyond a limit: no motion towards it; away from it stays free.
  p = joint_limit_penalties(2.0, lo, hi);
  EXPECT_EQ(p.positive, 0.0);
  EXPECT_EQ(p.negative, 1.0);
  p = joint_limit_penalties(-1.5, lo, hi);
  EXPECT_EQ(p.negative, 0.0);
  EXPECT_EQ(p.positive, 1.0);
  p = joint_limit_penalties(0.3, 0.3, 0.3);  // locked joint
  EXPECT_EQ(p.negative, 0.0);
  EXPECT_EQ(p.positive, 0.0);
  EXPECT_THROW(joint_limit_penalties(0.0, 1.0, -1.0), Error);
  EXPECT_THROW(joint_limit_potential(0.0, 1.0, 1.0), Error);
}

struct BaxterState {
  model::Robot robot = test::baxter_thesis();
  Eigen::VectorXd lo = robot.limits().position_lower, hi = robot.limits().position_upper;
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) const {
    kinematics::Workspace ws(robot);
    kinematics::compute_forward(robot, q, ws);
    kinematics::Matrix6X J(6, robot.dof());
    kinematics::point_jacobian(robot, ws, test::tip_point(robot), J);
    return J;
  }
};

TEST(ManipulabilityExtended, NeverAboveWAndEqualAtMidRange) {
  const BaxterState b;
  std::mt19937 rng(82);
  std::normal_distribution<double> g;
  for (int c = 0; c < test::scaled_count(300); ++c) {
    const Eigen::VectorXd q = test::random_configuration(rng, b.robot);
    const Eigen::VectorXd qd = Eigen::VectorXd::NullaryExpr(7, [&] { return g(rng); });
    for (const int rows : {3, 6}) {
      const Eigen::MatrixXd J = b.jacobian(q).topRows(rows);
      const double w = manipulability::yoshikawa(J);
      const double wem = manipulability::extended_manipulability(J, q, qd, b.lo, b.hi);
      EXPECT_GE(wem, 0.0);
      EXPECT_LE(wem, w * (1.0 + 1e-14));  // every column scaled by p_i <= 1
    }
  }
  // At mid-range every h_i = 0: w_em = w exactly, whatever the velocities.
  const Eigen::VectorXd mid = 0.5 * (b.lo + b.hi);
  const Eigen::MatrixXd J = b.jacobian(mid);
  EXPECT_EQ(manipulability::extended_manipulability(J, mid, Eigen::VectorXd::Ones(7), b.lo, b.hi),
            manipulability::yoshikawa(J));
  // Approaching mid-range: w_em -> w, and h ~ 8 t / range near the middle, so 1 - w_em / w = O(t).
  double previous_gap = 1.0;
  for (double t : {0.5, 0.1, 1e-2, 1e-3, 1e-4}) {
    const Eigen::VectorXd q = mid + t * (b.hi - mid);
    const Eigen::MatrixXd Jq = b.jacobian(q);
    const double gap = 1.0 - manipulability::extended_manipulability(Jq, q, Eigen::VectorXd::Ones(7), b.lo, b.hi) /
                                 manipulability::yoshikawa(Jq);
    EXPECT_LT(gap, previous_gap);
    EXPECT_LE(gap, 40.0 * t);
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 1e-2);
}

TEST(ManipulabilityExtended, PenaltyScalesTheJointsColumn) {
  // Joint 7 (index 6, beyond the 6 task rows: a row-wise reading of eq 2.65 could not reach it) close
  // to its upper limit: moving up is penalized, moving down is not.
  const BaxterState b;
  Eigen::VectorXd q = 0.5 * (b.lo + b.hi);
  q[6] = b.hi[6] - 0.02;
  const Eigen::MatrixXd J = b.jacobian(q);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(7);
  Eigen::MatrixXd J_em(6, 7);
  const double p = joint_limit_penalties(q[6], b.lo[6], b.hi[6]).positive;
  ASSERT_LT(p, 0.1);
  qd[6] = 1.0;
  manipulability::extended_jacobian(J, q, qd, b.lo, b.hi, J_em);
  EXPECT_EQ(J_em.leftCols(6), J.leftCols(6));  // the other joints sit at mid-range
  EXPECT_EQ(J_em.col(6), p * J.col(6));
  qd[6] = -1.0;
  manipulability::extended_jacobian(J, q, qd, b.lo, b.hi, J_em);
  EXPECT_EQ(J_em, J);
  qd[6] = 0.0;  // at rest: the conservative (smaller) factor
  manipulability::extended_jacobian(J, q, qd, b.lo, b.hi, J_em);
  EXPECT_EQ(J_em.col(6), p * J.col(6));
  // For the 6 x 7 pose Jacobian, column scaling by p multiplies w by between p and 1.
  const double w = manipulability::yoshikawa(J);
  qd[6] = 1.0;
  const double wem = manipulability::extended_manipulability(J, q, qd, b.lo, b.hi);
  EXPECT_LT(wem, w);
  EXPECT_GE(wem, p * w);
  EXPECT_THROW(manipulability::extended_manipulability(J, q.head(6), qd, b.lo, b.hi), Error);
}

}  // namespace
}  // namespace holotrack
