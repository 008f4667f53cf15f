#include "holotrack/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>

namespace holotrack::geometry {
namespace {

constexpr double kTiny = 1e-14;  // squared lengths (m^2) below this count as zero

// Two axis points at distance c with radii: the signed gap and the unit normal from b towards a.
Nearest between_points(const Eigen::Vector3d& on_body, const Eigen::Vector3d& on_obstacle, double radii_m, double s,
                       const Eigen::Vector3d& fallback_normal) {
  Nearest out;
  out.s = s;
  out.on_body_m = on_body;
  out.on_obstacle_m = on_obstacle;
  const Eigen::Vector3d d = on_body - on_obstacle;
  const double length = d.norm();
  out.normal = length > 1e-12 ? Eigen::Vector3d(d / length) : fallback_normal;
  out.distance_m = length - radii_m;
  return out;
}

// A unit vector orthogonal to v (for the normal when the two axes meet).
Eigen::Vector3d any_orthogonal(const Eigen::Vector3d& v) {
  const Eigen::Vector3d other = std::abs(v.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d w = v.cross(other);
  return w.squaredNorm() > kTiny ? Eigen::Vector3d(w.normalized()) : Eigen::Vector3d::UnitZ();
}

}  // namespace

void closest_segment_segment(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                             const Eigen::Vector3d& q2, double& s, double& t) {
  // Minimise |p1 + s d1 - p2 - t d2|^2 over the unit square: the stationary point of the unconstrained problem,
  // clamped, then the other parameter re-solved and clamped (exact for a convex quadratic on a box in 2-D).
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  if (a <= kTiny && e <= kTiny) {
    s = t = 0.0;
    return;
  }
  if (a <= kTiny) {
    s = 0.0;
    t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= kTiny) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;  // >= 0; 0 when parallel
  s = denom > kTiny * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.5;
  t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

Nearest body_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius_m, const Shape& obstacle) {
  const Eigen::Vector3d axis = q - p;
  if (const auto* sphere = std::get_if<Sphere>(&obstacle)) {
    const double a = axis.squaredNorm();
    const double s = a > kTiny ? std::clamp(axis.dot(sphere->center_m - p) / a, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d on_body = p + s * axis;
    return between_points(on_body, sphere->center_m, radius_m + sphere->radius_m, s,
                          a > kTiny ? any_orthogonal(axis) : Eigen::Vector3d::UnitZ());
  }
  if (const auto* capsule = std::get_if<Capsule>(&obstacle)) {
    double s = 0.0, t = 0.0;
    closest_segment_segment(p, q, capsule->a_m, capsule->b_m, s, t);
    const Eigen::Vector3d on_body = p + s * axis, on_obstacle = capsule->a_m + t * (capsule->b_m - capsule->a_m);
    const Eigen::Vector3d cross = axis.cross(capsule->b_m - capsule->a_m);
    return between_points(on_body, on_obstacle, radius_m + capsule->radius_m, s,
                          cross.squaredNorm() > kTiny ? Eigen::Vector3d(cross.normalized()) : any_orthogonal(axis));
  }
  const Plane& plane = std::get<Plane>(obstacle);
  // The lower end of the segment along the normal; s = 1/2 when the segment is parallel to the plane (the
  // derivative is then the mean of the two ends', continuous across the tie).
  const double hp = plane.normal.dot(p) - plane.offset_m, hq = plane.normal.dot(q) - plane.offset_m;
  Nearest out;
  out.s = std::abs(hp - hq) <= 1e-12 ? 0.5 : (hp < hq ? 0.0 : 1.0);
  out.on_body_m = p + out.s * axis;
  out.normal = plane.normal;
  const double h = std::min(hp, hq);
  out.on_obstacle_m = out.on_body_m - (plane.normal.dot(out.on_body_m) - plane.offset_m) * plane.normal;
  out.distance_m = h - radius_m;
  return out;
}

}  // namespace holotrack::geometry
