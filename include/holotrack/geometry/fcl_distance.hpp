#pragma once
// The same body-to-obstacle distances through FCL (the Flexible Collision Library, Debian libfcl-dev): the general
// path for shapes without a closed form here, and the independent oracle of the closed forms in shapes.hpp.
// Not for the control step: one query allocates (tests/geometry/fcl_distance_test.cpp counts it).
// Returns FCL's distance for separated shapes (> 0) and writes the nearest points of the two surfaces;
// for overlapping shapes FCL reports a negative value whose size depends on the solver (not the penetration depth).
// A plane is modelled as a large box (fcl_distance.cpp says why), valid for bodies within 10 m of the plane.
#include <Eigen/Core>

#include "holotrack/geometry/shapes.hpp"

namespace holotrack::geometry {

double fcl_body_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius_m, const Shape& obstacle,
                         Eigen::Vector3d* on_body_surface = nullptr, Eigen::Vector3d* on_obstacle_surface = nullptr);

}  // namespace holotrack::geometry
