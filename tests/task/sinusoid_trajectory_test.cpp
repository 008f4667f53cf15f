// SinusoidTrajectory: eqs 4.9 and 4.15 at chosen times against the thesis formulas evaluated by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "holotrack/task/trajectory.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;
using task::SinusoidTrajectory;

const Eigen::Vector3d kStart(1.071, -0.109, 0.326);  // Table 4.3, m

Eigen::Vector3d velocity(const task::Trajectory& w, double t) {
  Eigen::Vector3d p, v;
  w.evaluate(t, p, v);
  return v;
}

TEST(SinusoidTrajectory, Eq49AtChosenTimes) {
  const auto w = SinusoidTrajectory::thesis_4_9(kStart);
  // p_d(t) - p(0) = [15 sin(pi t/20), 45 sin(2 pi t/20), 30 sin(2 pi t/20)] mm.
  // t = 5 s: [15 sin(pi/4), 45 sin(pi/2), 30 sin(pi/2)] = [10.6066017, 45, 30] mm.
  EXPECT_NEAR(1e3 * (w.position_m(5.0) - kStart).x(), 10.6066017, 1e-7);
  EXPECT_NEAR(1e3 * (w.position_m(5.0) - kStart).y(), 45.0, 1e-9);
  EXPECT_NEAR(1e3 * (w.position_m(5.0) - kStart).z(), 30.0, 1e-9);
  // t = 10 s: [15, 45 sin(pi), 30 sin(pi)] = [15, 0, 0] mm.
  EXPECT_NEAR(1e3 * (w.position_m(10.0) - kStart).x(), 15.0, 1e-9);
  EXPECT_NEAR(1e3 * (w.position_m(10.0) - kStart).y(), 0.0, 1e-9);
  // t = 0: the start itself (eq 4.9 is about p(0)).
  EXPECT_LT((w.position_m(0.0) - kStart).norm(), 1e-15);
  // Velocity at t = 0: [15 pi/20, 45 pi/10, 30 pi/10] mm/s = [2.35619449, 14.1371669, 9.42477796] mm/s.
  EXPECT_NEAR(1e3 * velocity(w, 0.0).x(), 2.35619449, 1e-8);
  EXPECT_NEAR(1e3 * velocity(w, 0.0).y(), 14.1371669, 1e-7);
  EXPECT_NEAR(1e3 * velocity(w, 0.0).z(), 9.42477796, 1e-8);
}

TEST(SinusoidTrajectory, Eq415AtChosenTimes) {
  const auto w = SinusoidTrajectory::thesis_4_15(kStart);
  // p_d(t) - p(0) = [15 sin(pi t/20), 66 cos(2 pi t/20) - 66, 30 sin(2 pi t/20)] mm.
  EXPECT_LT((w.position_m(0.0) - kStart).norm(), 1e-15);               // cos 0 = 1
  EXPECT_NEAR(1e3 * (w.position_m(5.0) - kStart).y(), -66.0, 1e-9);    // 66 cos(pi/2) - 66
  EXPECT_NEAR(1e3 * (w.position_m(10.0) - kStart).y(), -132.0, 1e-9);  // 66 cos(pi) - 66
  // t = 12 s: 66 cos(1.2 pi) - 66 = -66 (1 + cos(pi/5)) = -66 (1 + 0.80901699) = -119.395122 mm,
  // and x = 15 sin(0.6 pi) = 15 cos(pi/10) = 15 * 0.95105652 = 14.2658477 mm.
  EXPECT_NEAR(1e3 * (w.position_m(12.0) - kStart).y(), -119.395122, 1e-6);
  EXPECT_NEAR(1e3 * (w.position_m(12.0) - kStart).x(), 14.2658477, 1e-6);
  // y velocity: -66 (pi/10) sin(pi t/10); at t = 5 s: -20.7345115 mm/s.
  EXPECT_NEAR(1e3 * velocity(w, 5.0).y(), -20.7345115, 1e-7);
}

TEST(SinusoidTrajectory, VelocityEqualsCentralDifferences) {
  const SinusoidTrajectory w(kStart, Eigen::Vector3d(0.01, 0, -0.02),
                             {std::vector<task::SinusoidTerm>{{0.015, 0.157, 0.0}, {0.004, 2.0, 0.3}},
                              std::vector<task::SinusoidTerm>{{0.045, 0.314, 1.0}}, std::vector<task::SinusoidTerm>{}});
  const double h = 1e-5;
  double worst = 0;
  for (double t = 0.0; t < 40.0; t += 0.37) {
    const Eigen::Vector3d fd = (w.position_m(t + h) - w.position_m(t - h)) / (2 * h);
    worst = std::max(worst, (fd - velocity(w, t)).lpNorm<Eigen::Infinity>());
  }
  // Truncation h^2 a w^3 / 6 = 1e-10 * 0.004 * 8 / 6 ~ 5e-13; rounding eps |p| / h ~ 2e-16 * 1.1 / 1e-5 = 2.5e-11.
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace holotrack
