// The final safety guard of every method (control::command_box, control::guard_command), against a brute-force
// scan of the feasible velocities and the defining properties of a projection onto a box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "holotrack/control/command_guard.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using Eigen::VectorXd;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

model::JointLimits limits_of(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.2, 2.0);
  model::JointLimits l{VectorXd(n), VectorXd(n), VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    l.position_lower[i] = -u(rng);
    l.position_upper[i] = u(rng);
    l.velocity_max[i] = u(rng);
  }
  return l;
}

TEST(CommandBox, EqualsTheSetOfVelocitiesFeasibleForOnePeriodByBruteForce) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int samples = 20001;
  double worst = 0.0;
  for (int trial = 0; trial < test::scaled_count(200); ++trial) {
    const int n = 3;
    const auto limits = limits_of(n, rng);
    const double T = std::pow(10.0, -3.0 + 3.0 * unit(rng));  // 1 ms .. 1 s
    VectorXd theta(n);
    for (int i = 0; i < n; ++i) {
      const double lo = limits.position_lower[i], hi = limits.position_upper[i];
      theta[i] = lo + (hi - lo) * unit(rng);
      if (trial % 5 == 0) theta[i] = i == 0 ? hi : lo;  // at a limit
    }
    VectorXd lower(n), upper(n);
    control::command_box(limits, theta, T, lower, upper);
    for (int i = 0; i < n; ++i) {
      // Scan u over [-2v, 2v]: feasible when |u| <= v and theta + u T stays in the range.
      const double v = limits.velocity_max[i], step = 4.0 * v / (samples - 1);
      double lo = kInf, hi = -kInf;
      for (int s = 0; s < samples; ++s) {
        const double u = -2.0 * v + s * step;
        const double next = theta[i] + u * T;
        if (std::abs(u) <= v && next >= limits.position_lower[i] && next <= limits.position_upper[i]) {
          lo = std::min(lo, u);
          hi = std::max(hi, u);
        }
      }
      ASSERT_TRUE(std::isfinite(lo)) << "u = 0 is always feasible inside the range";
      // The scan resolves the box to one grid step.
      EXPECT_NEAR(lower[i], lo, 1.001 * step) << "trial " << trial << " joint " << i;
      EXPECT_NEAR(upper[i], hi, 1.001 * step) << "trial " << trial << " joint " << i;
      worst = std::max({worst, std::abs(lower[i] - lo) / step, std::abs(upper[i] - hi) / step});
      EXPECT_LE(lower[i], 0.0);
      EXPECT_GE(upper[i], 0.0);
    }
  }
  std::cout << "[ max err  ] command_box vs brute-force scan: " << worst << " grid steps\n";
}

TEST(GuardCommand, IsTheProjectionOntoTheBoxAndReportsChanges) {
  std::mt19937 rng(32);
  std::normal_distribution<double> g(0.0, 2.0);
  for (int trial = 0; trial < test::scaled_count(500); ++trial) {
    const int n = 7;
    const auto limits = limits_of(n, rng);
    const double T = 0.05;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    VectorXd theta(n);
    for (int i = 0; i < n; ++i)
      theta[i] = limits.position_lower[i] + (limits.position_upper[i] - limits.position_lower[i]) * unit(rng);
    VectorXd u(n);
    for (int i = 0; i < n; ++i) u[i] = g(rng);
    VectorXd lower(n), upper(n);
    control::command_box(limits, theta, T, lower, upper);
    VectorXd guarded = u;
    const bool changed = control::guard_command(limits, theta, T, guarded);
    bool expect_change = false;
    for (int i = 0; i < n; ++i) {
      EXPECT_GE(guarded[i], lower[i]);
      EXPECT_LE(guarded[i], upper[i]);
      // A projection onto an interval: unchanged inside, the nearest end outside.
      if (u[i] >= lower[i] && u[i] <= upper[i]) {
        EXPECT_EQ(guarded[i], u[i]);
      } else {
        EXPECT_EQ(guarded[i], u[i] < lower[i] ? lower[i] : upper[i]);
        expect_change = true;
      }
      // One period later the joint is in its range and |u| within its velocity limit.
      const double next = theta[i] + guarded[i] * T;
      EXPECT_LE(next, limits.position_upper[i] + 1e-12);
      EXPECT_GE(next, limits.position_lower[i] - 1e-12);
      EXPECT_LE(std::abs(guarded[i]), limits.velocity_max[i]);
    }
    EXPECT_EQ(changed, expect_change);
    VectorXd again = guarded;
    EXPECT_FALSE(control::guard_command(limits, theta, T, again));  // idempotent
    EXPECT_EQ(again, guarded);
  }
}

TEST(GuardCommand, OutOfRangeNanAndDegeneratePeriods) {
  model::JointLimits limits{VectorXd::Constant(3, -1.0), VectorXd::Constant(3, 1.0), VectorXd::Constant(3, 0.5)};
  // Outside the range: the joint may only move back, as fast as allowed (and no further than the range).
  VectorXd theta(3);
  theta << 1.2, -1.01, 0.0;
  VectorXd u(3);
  u << 0.4, -0.3, 0.2;
  EXPECT_TRUE(control::guard_command(limits, theta, 0.1, u));
  EXPECT_DOUBLE_EQ(u[0], -0.5);   // 0.2 rad away: back at the velocity limit
  EXPECT_NEAR(u[1], 0.1, 1e-12);  // 0.01 rad away: exactly back to the range in one period
  EXPECT_DOUBLE_EQ(u[2], 0.2);    // inside: untouched
  // NaN angle: that joint stops; NaN command: 0 then clipped; both flagged.
  theta << kNan, 0.0, 0.0;
  u << 0.3, kNan, 0.1;
  EXPECT_TRUE(control::guard_command(limits, theta, 0.1, u));
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
  EXPECT_EQ(u[2], 0.1);
  // Period -> 0: the box becomes the velocity limits (the joint-limit term (theta+ - theta)/T grows without bound).
  theta << 0.5, -0.5, 0.999;
  VectorXd lower(3), upper(3);
  control::command_box(limits, theta, 1e-12, lower, upper);
  EXPECT_EQ(lower, VectorXd::Constant(3, -0.5));
  EXPECT_EQ(upper, VectorXd::Constant(3, 0.5));
  // T = 0, negative or NaN (rejected by validation, still guarded): the velocity limits.
  for (const double T : {0.0, -0.05, kNan}) {
    control::command_box(limits, theta, T, lower, upper);
    EXPECT_EQ(lower, VectorXd::Constant(3, -0.5));
    EXPECT_EQ(upper, VectorXd::Constant(3, 0.5));
  }
  // Unbounded position range (a continuous joint): the velocity limits.
  model::JointLimits open{VectorXd::Constant(1, -kInf), VectorXd::Constant(1, kInf), VectorXd::Constant(1, 2.0)};
  VectorXd l1(1), u1(1);
  control::command_box(open, VectorXd::Constant(1, 123.0), 0.05, l1, u1);
  EXPECT_EQ(l1[0], -2.0);
  EXPECT_EQ(u1[0], 2.0);
}

}  // namespace
}  // namespace holotrack
