// Closed-form body-to-obstacle distances (geometry/shapes.hpp) against closed forms written out here, a brute-force
// search for segment pairs, and FCL (geometry/fcl_distance.hpp) on random separated shapes; the derivative
// d' = n . ((1 - s) p' + s q') against central differences. FCL's allocations in one query are counted.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include "holotrack/geometry/fcl_distance.hpp"
#include "holotrack/geometry/shapes.hpp"
#include "support/allocation_counter.hpp"

namespace holotrack {
namespace {

using geometry::body_distance;
using geometry::Capsule;
using geometry::Plane;
using geometry::Sphere;
using test::allocations_during;

Eigen::Vector3d random_point(std::mt19937& rng, double scale = 0.5) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

TEST(BodyDistance, SphereToSphereIsTheCentreGapMinusTheRadii) {
  std::mt19937 rng(1);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d a = random_point(rng), c = random_point(rng);
    const double ra = 0.05 + 0.1 * std::uniform_real_distribution<double>()(rng), rc = 0.1;
    const auto n = body_distance(a, a, ra, Sphere{c, rc});
    EXPECT_NEAR(n.distance_m, (a - c).norm() - ra - rc, 1e-15);
    EXPECT_NEAR((n.normal - (a - c).normalized()).norm(), 0.0, 1e-12);
  }
}

TEST(BodyDistance, PointToPlaneIsTheSignedHeight) {
  std::mt19937 rng(2);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d x = random_point(rng), normal = random_point(rng).normalized();
    const double offset = 0.1, r = 0.02;
    EXPECT_NEAR(body_distance(x, x, r, Plane{normal, offset}).distance_m, normal.dot(x) - offset - r, 1e-15);
    // A segment: the lower of its ends.
    const Eigen::Vector3d y = random_point(rng);
    EXPECT_NEAR(body_distance(x, y, r, Plane{normal, offset}).distance_m,
                std::min(normal.dot(x), normal.dot(y)) - offset - r, 1e-15);
  }
}

// Brute force: the minimum over a 201 x 201 grid of (s, t), refined three times by grids of the same size around the
// best point (final spacing 1e-8 in s and t).
double brute_segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                              const Eigen::Vector3d& q2) {
  double best = INFINITY, bs = 0, bt = 0;
  auto scan = [&](double s0, double s1, double t0, double t1) {
    const int N = 200;
    for (int i = 0; i <= N; ++i)
      for (int j = 0; j <= N; ++j) {
        const double s = std::clamp(s0 + (s1 - s0) * i / N, 0.0, 1.0), t = std::clamp(t0 + (t1 - t0) * j / N, 0.0, 1.0);
        const double d = ((p1 + s * (q1 - p1)) - (p2 + t * (q2 - p2))).norm();
        if (d < best) best = d, bs = s, bt = t;
      }
  };
  scan(0, 1, 0, 1);
  for (double half = 0.01; half > 1e-7; half *= 0.01) scan(bs - half, bs + half, bt - half, bt + half);
  return best;
}

TEST(BodyDistance, SegmentToSegmentMatchesBruteForce) {
  std::mt19937 rng(3);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p1 = random_point(rng), q1 = random_point(rng), p2 = random_point(rng);
    // every fifth pair is parallel, every seventh degenerates to a point
    const Eigen::Vector3d q2 = k % 5 == 0 ? Eigen::Vector3d(p2 + 0.7 * (q1 - p1)) : k % 7 == 0 ? p2 : random_point(rng);
    const auto n = body_distance(p1, q1, 0.0, Capsule{p2, q2, 0.0});
    // The final grid spacing is 1e-8 in s and t on segments below ~1.7 m: the brute force is above the minimum by
    // at most ~2e-8 m; the closed form can only be lower (it is exact).
    const double brute = brute_segment_distance(p1, q1, p2, q2);
    EXPECT_LE(n.distance_m, brute + 1e-12);
    EXPECT_NEAR(n.distance_m, brute, 1e-7) << k;
  }
}

TEST(BodyDistance, AgreesWithFclOnSeparatedShapes) {
  std::mt19937 rng(4);
  int compared = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d p = random_point(rng), q = random_point(rng);
    const double r = 0.03;
    const geometry::Shape shapes[3] = {Sphere{random_point(rng), 0.08},
                                       Capsule{random_point(rng), random_point(rng), 0.05},
                                       Plane{random_point(rng).normalized(), -0.6}};
    for (const auto& shape : shapes) {
      const double closed = body_distance(p, q, r, shape).distance_m;
      if (closed < 1e-3) continue;  // FCL reports overlap differently (header); compare separated shapes
      const double fcl = geometry::fcl_body_distance(p, q, r, shape);
      // FCL's sphere/capsule/half-space pairs are solved by specialised routines or GJK (libccd) to ~1e-6 m.
      EXPECT_NEAR(closed, fcl, 1e-6) << "case " << k << " shape " << shape.index();
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
}

TEST(BodyDistance, DerivativeIsTheNormalAlongTheNearestPointsMotion) {
  std::mt19937 rng(5);
  const double h = 1e-7;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d p = random_point(rng), q = random_point(rng), vp = random_point(rng), vq = random_point(rng);
    const geometry::Shape shapes[3] = {Sphere{random_point(rng), 0.05},
                                       Capsule{random_point(rng), random_point(rng), 0.05},
                                       Plane{random_point(rng).normalized(), -0.6}};
    for (const auto& shape : shapes) {
      const auto n = body_distance(p, q, 0.02, shape);
      const double analytic = n.normal.dot((1 - n.s) * vp + n.s * vq);
      const double fd = (body_distance(p + h * vp, q + h * vq, 0.02, shape).distance_m -
                         body_distance(p - h * vp, q - h * vq, 0.02, shape).distance_m) /
                        (2 * h);
      // central differences: truncation ~h^2 |d'''| ~ 1e-12, roundoff ~eps / h ~ 2e-9; kinks (the nearest point
      // switching end, a tie of the plane's ends) are where the two sides differ: skip those rare samples.
      const double left = (n.distance_m - body_distance(p - h * vp, q - h * vq, 0.02, shape).distance_m) / h;
      const double right = (body_distance(p + h * vp, q + h * vq, 0.02, shape).distance_m - n.distance_m) / h;
      if (std::abs(left - right) > 1e-5) continue;
      EXPECT_NEAR(analytic, fd, 1e-6) << k;
    }
  }
}

TEST(BodyDistance, ClosedFormAllocatesNothingAndFclQueriesAreCounted) {
  const Eigen::Vector3d p(0, 0, 0), q(0.3, 0, 0);
  const geometry::Shape shapes[3] = {Sphere{Eigen::Vector3d(0.1, 0.3, 0), 0.05},
                                     Capsule{Eigen::Vector3d(0, 0.3, -0.1), Eigen::Vector3d(0.2, 0.3, 0.1), 0.05},
                                     Plane{Eigen::Vector3d::UnitZ(), -0.2}};
  const char* names[3] = {"sphere", "capsule", "plane (box)"};
  double d = 0;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(allocations_during([&] { d += body_distance(p, q, 0.02, shapes[k]).distance_m; }), 0) << names[k];
    std::optional<geometry::FclDistance> built;
    const long setup = allocations_during([&] { built.emplace(shapes[k], 0.02, 0.3); });
#ifdef HOLOTRACK_COUNT_MALLOC
    EXPECT_GT(setup, 0) << "the counter must see the set-up's allocations";
#endif
    geometry::FclDistance& query = *built;
    d += query.distance(p, q);  // first query
    const Eigen::Vector3d shift(0.01, 0.02, 0.0);
    const long allocations = allocations_during([&] { d += query.distance(p + shift, q + shift); });
    std::printf("[ measured ] FCL capsule-%s distance query on prebuilt objects: %ld heap allocations\n", names[k],
                allocations);
    RecordProperty(std::string("fcl_allocations_") + std::to_string(k), static_cast<int>(allocations));
  }
  EXPECT_TRUE(std::isfinite(d));
}

}  // namespace
}  // namespace holotrack
