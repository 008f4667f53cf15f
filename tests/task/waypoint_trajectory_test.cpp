// WaypointTrajectory: the clamped cubic spline against closed forms and exact finite-difference identities.
#include "holotrack/task/waypoint_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "holotrack/error.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using task::Waypoint;
using task::WaypointTrajectory;

Eigen::Vector3d position(const WaypointTrajectory& w, double t) { return w.position_m(t); }
Eigen::Vector3d velocity(const WaypointTrajectory& w, double t) {
  Eigen::Vector3d p, v;
  w.evaluate(t, p, v);
  return v;
}

// Random waypoints: times with gaps in [0.3, 2] s, positions within +-0.2 m.
std::vector<Waypoint> random_waypoints(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> gap(0.3, 2.0), pos(-0.2, 0.2);
  std::vector<Waypoint> out;
  double t = gap(rng) - 0.3;
  for (int k = 0; k < count; ++k) {
    out.push_back({t, Eigen::Vector3d(pos(rng), pos(rng), pos(rng))});
    t += gap(rng);
  }
  return out;
}

TEST(WaypointTrajectory, InterpolatesEveryPointAndStopsAtTheEnds) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < test::scaled_count(20); ++trial) {
    const auto points = random_waypoints(rng, 2 + trial % 8);
    const Eigen::Vector3d origin(1.0, -0.1, 0.3);
    const WaypointTrajectory w(points, origin);
    for (const auto& p : points) {
      // The knot value is a p_k + b p_{k+1} with a or b exactly 1 (or the held end value): rounding only.
      EXPECT_LT((position(w, p.t_s) - (origin + p.position_m)).norm(), 1e-15) << "t = " << p.t_s;
    }
    // Clamped ends: zero velocity at the first and last point, and held outside.
    EXPECT_LT(velocity(w, points.front().t_s).norm(), 1e-15);
    EXPECT_LT(velocity(w, points.front().t_s + 1e-9).norm(), 1e-6);  // |v| <= |a| 1e-9 s with |a| < 1e3 m/s^2
    EXPECT_LT(velocity(w, points.back().t_s - 1e-9).norm(), 1e-6);
    EXPECT_EQ(position(w, points.front().t_s - 5.0), origin + points.front().position_m);
    EXPECT_EQ(position(w, points.back().t_s + 5.0), origin + points.back().position_m);
    EXPECT_EQ(velocity(w, points.back().t_s + 5.0), Eigen::Vector3d::Zero());
  }
}

TEST(WaypointTrajectory, VelocityEqualsCentralDifferencesOfPosition) {
  std::mt19937 rng(11);
  const double h = 1e-6;
  double worst = 0.0;
  for (int trial = 0; trial < test::scaled_count(20); ++trial) {
    const auto points = random_waypoints(rng, 6);
    const WaypointTrajectory w(points);
    std::uniform_real_distribution<double> when(points.front().t_s + 2 * h, points.back().t_s - 2 * h);
    for (int i = 0; i < 50; ++i) {
      double t = when(rng);
      // Keep the stencil inside one piece (a knot inside it would only add an O(h^2 jerk jump) term anyway).
      for (const auto& p : points)
        if (std::abs(t - p.t_s) < 2 * h) t += 4 * h;
      const Eigen::Vector3d fd = (position(w, t + h) - position(w, t - h)) / (2 * h);
      worst = std::max(worst, (fd - velocity(w, t)).lpNorm<Eigen::Infinity>());
    }
  }
  // Truncation h^2 |p'''| / 6 < 1e-12 * 1e2 m/s^3; rounding eps |p| / h ~ 2e-16 * 0.2 / 1e-6 = 4e-11 m/s.
  EXPECT_LT(worst, 1e-8);
}

// On each piece the position is a cubic and the velocity a quadratic, so extrapolating the left piece to a knot
// with the exact polynomial extrapolation formulas gives its left limits; they must equal the right piece's values.
TEST(WaypointTrajectory, FirstAndSecondDerivativesAreContinuousAtTheKnots) {
  std::mt19937 rng(3);
  const double h = 1e-3;  // well below the shortest gap (0.3 s): the stencils stay in the left piece
  double worst_p = 0, worst_v = 0, worst_a = 0;
  for (int trial = 0; trial < test::scaled_count(20); ++trial) {
    const auto points = random_waypoints(rng, 7);
    const WaypointTrajectory w(points);
    for (std::size_t k = 1; k + 1 < points.size(); ++k) {
      const double t = points[k].t_s;
      auto p = [&](int i) { return position(w, t - i * h); };
      auto v = [&](int i) { return velocity(w, t - i * h); };
      const Eigen::Vector3d p_left = 4 * p(1) - 6 * p(2) + 4 * p(3) - p(4);  // exact for cubics
      const Eigen::Vector3d v_left = 3 * v(1) - 3 * v(2) + v(3);             // exact for quadratics
      // Acceleration: one-sided 3-point derivative of v on each side, exact for quadratics.
      const Eigen::Vector3d a_left = (3 * v_left - 4 * v(1) + v(2)) / (2 * h);
      const Eigen::Vector3d a_right = (-3 * velocity(w, t) + 4 * velocity(w, t + h) - velocity(w, t + 2 * h)) / (2 * h);
      worst_p = std::max(worst_p, (p_left - position(w, t)).norm());
      worst_v = std::max(worst_v, (v_left - velocity(w, t)).norm());
      worst_a = std::max(worst_a, (a_left - a_right).norm());
    }
  }
  // Rounding only: |p| ~ 0.2 m times the stencil weights (15) times eps; velocity ~ 1 m/s times 7 eps; the
  // acceleration divides velocity rounding (~1e-15 m/s) by 2h.
  EXPECT_LT(worst_p, 1e-13);
  EXPECT_LT(worst_v, 1e-12);
  EXPECT_LT(worst_a, 1e-9);
}

TEST(WaypointTrajectory, ReproducesACubicWhoseEndSlopesAreZero) {
  // p(t) = c + k (t^3/3 - (t0 + t1) t^2 / 2 + t0 t1 t) has p'(t) = k (t - t0)(t - t1): zero at both ends, so the
  // clamped spline through any of its samples is p itself (the spline is the unique C2 piecewise cubic).
  const double t0 = 1.0, t1 = 4.0;
  const Eigen::Vector3d c(0.5, -0.2, 0.1), k(0.03, -0.05, 0.011);
  auto exact = [&](double t) { return Eigen::Vector3d(c + k * (t * t * t / 3 - (t0 + t1) * t * t / 2 + t0 * t1 * t)); };
  auto exact_v = [&](double t) { return Eigen::Vector3d(k * (t - t0) * (t - t1)); };
  std::vector<Waypoint> points;
  for (double t : {1.0, 1.7, 2.2, 3.1, 3.35, 4.0}) points.push_back({t, exact(t)});
  const WaypointTrajectory w(points);
  double worst_p = 0, worst_v = 0;
  for (double t = t0; t <= t1; t += 0.01) {
    worst_p = std::max(worst_p, (position(w, t) - exact(t)).norm());
    worst_v = std::max(worst_v, (velocity(w, t) - exact_v(t)).norm());
  }
  // A linear solve of 6 unknowns per axis with entries ~1: a few eps of |p| ~ 0.5 m.
  EXPECT_LT(worst_p, 1e-14);
  EXPECT_LT(worst_v, 1e-14);
}

TEST(WaypointTrajectory, TwoPointsGiveTheSmoothstep) {
  // With zero end velocities the single piece is p0 + (p1 - p0)(3 s^2 - 2 s^3), s = (t - t0) / (t1 - t0).
  const Eigen::Vector3d p0(0.1, 0.2, 0.3), p1(0.4, -0.2, 0.35);
  const WaypointTrajectory w({{2.0, p0}, {5.0, p1}});
  for (double t = 2.0; t <= 5.0; t += 0.25) {
    const double s = (t - 2.0) / 3.0;
    EXPECT_LT((position(w, t) - (p0 + (p1 - p0) * (3 * s * s - 2 * s * s * s))).norm(), 1e-15);
    EXPECT_LT((velocity(w, t) - (p1 - p0) * (6 * s - 6 * s * s) / 3.0).norm(), 1e-15);
  }
}

TEST(WaypointTrajectory, OnePointIsHeld) {
  const WaypointTrajectory w({{1.0, Eigen::Vector3d(0.1, 0.2, 0.3)}}, Eigen::Vector3d(1, 1, 1));
  for (double t : {-1.0, 0.0, 1.0, 3.0}) {
    EXPECT_EQ(position(w, t), Eigen::Vector3d(1.1, 1.2, 1.3));
    EXPECT_EQ(velocity(w, t), Eigen::Vector3d::Zero());
  }
}

TEST(WaypointTrajectory, RefusesBadPoints) {
  auto key_of = [](const std::vector<Waypoint>& points) {
    try {
      WaypointTrajectory w(points);
    } catch (const Error& e) {
      return e.where().key;
    }
    return std::string("no error");
  };
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  EXPECT_EQ(key_of({}), "waypoints");
  EXPECT_EQ(key_of({{0.0, o}, {1.0, o}, {1.0, o}}), "waypoints[3]");
  EXPECT_EQ(key_of({{0.0, o}, {-1.0, o}}), "waypoints[2]");
  EXPECT_EQ(key_of({{0.0, o}, {1.0, Eigen::Vector3d(0, NAN, 0)}}), "waypoints[2]");
  EXPECT_EQ(key_of({{NAN, o}}), "waypoints[1]");
}

}  // namespace
}  // namespace holotrack
