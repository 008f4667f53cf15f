#pragma once
// Obstacle shapes and the closed-form signed distance from a body capsule to each of them, with the nearest points
// and the unit normal that give the distance's derivative (docs/obstacles.md).
// A body capsule is the set of points within radius_m of the segment p-q (p == q: a sphere).
// Signed distance: the gap between the two surfaces, negative when they overlap (then the depth along the normal).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <variant>

namespace holotrack::geometry {

struct Sphere {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};
struct Capsule {  // points within radius_m of the segment a-b
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero(), b_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};
struct Plane {  // the solid half-space normal . x <= offset_m; free space on the side the unit normal points to
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
};
using Shape = std::variant<Sphere, Capsule, Plane>;

struct Nearest {
  double distance_m = 0.0;                              // signed distance between the surfaces
  double s = 0.0;                                       // the body's nearest axis point is p + s (q - p), s in [0, 1]
  Eigen::Vector3d on_body_m = Eigen::Vector3d::Zero();  // nearest point of the body's axis (segment p-q)
  Eigen::Vector3d on_obstacle_m = Eigen::Vector3d::Zero();  // nearest point of the obstacle's axis / surface
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();        // unit, from the obstacle towards the body
};

// Closest points of segments p1-q1 and p2-q2: parameters s, t in [0, 1] (p1 + s (q1 - p1), p2 + t (q2 - p2)).
// Degenerate segments (points) are handled. No allocation.
void closest_segment_segment(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                             const Eigen::Vector3d& q2, double& s, double& t);

// Body capsule (p, q, radius) against an obstacle. The derivative of the distance along a motion of the body is
// d' = normal . ((1 - s) p' + s q') when the nearest points are unique (the envelope theorem). No allocation.
Nearest body_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius_m, const Shape& obstacle);

}  // namespace holotrack::geometry
