// Thesis 4.3's claims about w_b on Baxter (b = 4, position-only): it depends on theta_3 alone, vanishes
// at theta_3 = 0 and +-pi/2 and peaks near odd multiples of pi/4. Checked against the closed form
// w_b = w_max |sin(2 theta_3)|, whose constant comes from one evaluation and whose shape is independent.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "support/thesis_problem.hpp"
#include "holotrack/manipulability/constrained.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

class ThesisWb : public ::testing::Test {
 protected:
  double w_b(const Eigen::VectorXd& q) {
    kinematics::compute_forward(*problem.robot, q, ws);
    cj.compute(ws, false);
    return cj.w_b();
  }
  task::TrackingProblem problem = test::thesis_4_5_problem();
  kinematics::Workspace ws{*problem.robot};
  manipulability::ConstrainedJacobian cj{*problem.robot, problem.tip, problem.constraints[0], true};
};

TEST_F(ThesisWb, DependsOnTheta3AloneAsWmaxAbsSin2Theta3) {
  Eigen::VectorXd q = test::table_4_2_start();
  q[2] = pi / 4;
  const double w_max = w_b(q);
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int trial = 0; trial < test::scaled_count(2000); ++trial) {
    Eigen::VectorXd r(7);
    for (int i = 0; i < 7; ++i) r[i] = angle(rng);
    const double expected = w_max * std::abs(std::sin(2.0 * r[2]));
    // Both sides are products of O(1) terms; 1e-12 absolute covers the QR's rounding (w_max ~ 1.6e-4).
    EXPECT_NEAR(w_b(r), expected, 1e-12) << "theta = " << r.transpose();
  }
  EXPECT_NEAR(w_max, 1.6425e-4, 5e-8);  // the value recorded in docs/constrained.md
}

TEST_F(ThesisWb, VanishesAtZeroAndHalfPiAndPeaksAtOddQuarterPi) {
  Eigen::VectorXd q = test::table_4_2_start();
  for (double th3 : {0.0, pi / 2, -pi / 2}) {
    q[2] = th3;
    EXPECT_LT(w_b(q), 1e-12) << th3;
  }
  double best = 0.0, arg = 0.0;
  for (int i = 0; i <= 3000; ++i) {  // theta_3 over (0, pi/2), step ~5e-4 rad
    q[2] = (pi / 2) * i / 3000.0;
    const double w = w_b(q);
    if (w > best) best = w, arg = q[2];
  }
  EXPECT_NEAR(arg, pi / 4, 1e-3);
}

}  // namespace
}  // namespace holotrack
