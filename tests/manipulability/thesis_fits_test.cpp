// The thesis' curve fits of w_b and w_r (eqs 4.11-4.12, Table 4.5; manipulability/thesis_fits.hpp): their derivatives
// against central differences, eq 4.11's reading against the Fourier series of the exact index (w_b =
// w_max abs(sin 2 theta_3), tests/manipulability/thesis_wb_claims_test.cpp) and against the exact index itself,
// the regions of Figure 4.13 as printed, and how far eq 4.12 is from the exact w_r where the 4.5 study runs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/manipulability/thesis_fits.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

class ThesisFits : public ::testing::Test {
 protected:
  void at(const Eigen::VectorXd& q) {
    kinematics::compute_forward(*problem.robot, q, ws);
    cj.compute(ws, false);
  }
  task::TrackingProblem problem = test::thesis_4_5_problem();
  kinematics::Workspace ws{*problem.robot};
  manipulability::ConstrainedJacobian cj{*problem.robot, problem.tip, problem.constraints[0], true};
};

TEST_F(ThesisFits, DerivativesMatchCentralDifferences) {
  // h = 1e-6: truncation ~h^2 |f'''| ~ 1e-12 (|f'''| <= 8^3 1e-4 for w_b, O(1) for the quintic), roundoff
  // ~1e-16 |f| / h ~ 1e-11 for w_r (|w_r| ~ 1): 1e-8 absolute bounds both.
  const double h = 1e-6;
  for (double th3 = -3.0; th3 <= 3.0; th3 += 0.07)
    EXPECT_NEAR(manipulability::thesis_fit_w_b_derivative(th3),
                (manipulability::thesis_fit_w_b(th3 + h) - manipulability::thesis_fit_w_b(th3 - h)) / (2 * h), 1e-8)
        << th3;
  for (double th5 = -2.9; th5 <= 2.9; th5 += 0.3)
    for (double th6 = -1.4; th6 <= 2.0; th6 += 0.2) {
      const Eigen::Vector2d g = manipulability::thesis_fit_w_r_gradient(th5, th6);
      const int region = manipulability::thesis_fit_w_r_region(th5, th6);
      // Only where all four points lie in the same region (the fit is piecewise).
      if (manipulability::thesis_fit_w_r_region(th5 + h, th6) != region ||
          manipulability::thesis_fit_w_r_region(th5 - h, th6) != region ||
          manipulability::thesis_fit_w_r_region(th5, th6 + h) != region ||
          manipulability::thesis_fit_w_r_region(th5, th6 - h) != region)
        continue;
      const double d5 =
          (manipulability::thesis_fit_w_r(th5 + h, th6) - manipulability::thesis_fit_w_r(th5 - h, th6)) / (2 * h);
      const double d6 =
          (manipulability::thesis_fit_w_r(th5, th6 + h) - manipulability::thesis_fit_w_r(th5, th6 - h)) / (2 * h);
      EXPECT_NEAR(g[0], d5, 1e-8) << th5 << " " << th6;
      EXPECT_NEAR(g[1], d6, 1e-8) << th5 << " " << th6;
    }
}

// Eq 4.11 read with a second harmonic at 2 w and a2 = -1.333e-5 is the Fourier series of the exact index
// w_max abs(sin 2 theta_3): 2/pi, -4/(3 pi) and -4/(15 pi) of w_max are 1.046e-4, -6.97e-5 and -1.39e-5 for
// w_max = 1.643e-4 (the thesis: 1.048e-4, -6.922e-5, -1.333e-5, to 0.4 %, 0.7 % and 4 %), and it stays within
// 2.5e-5 (15 % of the peak; the truncated series misses the cusps at 0 and pi/2 by 2.2e-5) of the exact index. The
// equation as printed (both harmonics at w, a2 = -1.333e-4) misses it by 9.8e-5 or more.
TEST_F(ThesisFits, Eq411IsTheFourierSeriesOfTheExactWb) {
  Eigen::VectorXd q = test::table_4_2_start();
  q[2] = pi / 4;
  at(q);
  const double w_max = cj.w_b();
  EXPECT_NEAR(2.0 / pi * w_max, 1.048e-4, 0.01 * 1.048e-4);
  EXPECT_NEAR(-4.0 / (3.0 * pi) * w_max, -6.922e-5, 0.01 * 6.922e-5);
  EXPECT_NEAR(-4.0 / (15.0 * pi) * w_max, -1.333e-5, 0.05 * 1.333e-5);
  double worst = 0.0, worst_printed = 0.0;
  for (double th3 = -pi; th3 <= pi; th3 += pi / 90) {
    q[2] = th3;
    at(q);
    worst = std::max(worst, std::abs(manipulability::thesis_fit_w_b(th3) - cj.w_b()));
    const double printed = 1.048e-4 - 6.922e-5 * std::cos(3.994 * th3) - 2.868e-9 * std::sin(3.994 * th3) -
                           1.333e-4 * std::cos(3.994 * th3) - 5.355e-9 * std::sin(3.994 * th3);
    worst_printed = std::max(worst_printed, std::abs(printed - cj.w_b()));
  }
  EXPECT_LT(worst, 2.5e-5);
  EXPECT_GT(worst, 1.5e-5);  // the cusps: the fit is a truncated series, not the index
  EXPECT_GT(worst_printed, 9.5e-5);
}

TEST_F(ThesisFits, RegionsFollowFigure413AsPrinted) {
  // Boundaries theta_6 = +-0.3911 theta_5 - 0.565, region 3 below the right one, 2 below the left one.
  EXPECT_EQ(manipulability::thesis_fit_w_r_region(1.0, 0.3911 - 0.565 - 1e-3), 3);
  EXPECT_EQ(manipulability::thesis_fit_w_r_region(1.0, 0.3911 - 0.565 + 1e-3), 1);
  EXPECT_EQ(manipulability::thesis_fit_w_r_region(-1.0, 0.3911 - 0.565 - 1e-3), 2);
  EXPECT_EQ(manipulability::thesis_fit_w_r_region(-1.0, 0.3911 - 0.565 + 1e-3), 1);
  EXPECT_EQ(manipulability::thesis_fit_w_r_region(0.0, -0.566), 3);  // theta_5 >= 0 belongs to the right side
  // Region 1's fit at the origin is its constant c_00 (Table 4.5).
  EXPECT_DOUBLE_EQ(manipulability::thesis_fit_w_r(0.0, 0.0), 0.08138);
}

// Eq 4.12 against the exact w_r near Table 4.2's start (theta_5 = -pi/3, theta_6 = pi/4), where the 4.5 study runs:
// within 30 % of the index, but with the opposite sign of dw_r/dtheta_5 (the fit rises towards theta_5 = 0, the
// index falls), which is what KC climbs with gradients: thesis_fit. Measured: w_r 0.137 exact, 0.122 fitted.
TEST_F(ThesisFits, Eq412NearThe45StartHasTheIndexSizeButNotItsTheta5Slope) {
  const Eigen::VectorXd q = test::table_4_2_start();
  for (const double d5 : {-0.2, 0.0, 0.2})
    for (const double d6 : {-0.2, 0.0, 0.2}) {
      Eigen::VectorXd r = q;
      r[4] += d5;
      r[5] += d6;
      at(r);
      EXPECT_NEAR(manipulability::thesis_fit_w_r(r[4], r[5]), cj.w_r(), 0.3 * cj.w_r()) << d5 << " " << d6;
    }
  kinematics::compute_forward(*problem.robot, q, ws);
  cj.compute(ws, true);
  const Eigen::Vector2d fitted = manipulability::thesis_fit_w_r_gradient(q[4], q[5]);
  EXPECT_GT(cj.grad_w_r()[5] * fitted[1], 0.0);  // theta_6: the same sign
  EXPECT_LT(cj.grad_w_r()[4] * fitted[0], 0.0);  // theta_5: opposite signs
}

}  // namespace
}  // namespace holotrack
