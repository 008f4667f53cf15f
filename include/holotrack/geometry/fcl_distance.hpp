#pragma once
// The same body-to-obstacle distances through FCL (the Flexible Collision Library, Debian libfcl-dev): the general
// path for shapes without a closed form here, and the independent oracle of the closed forms in shapes.hpp.
// FCL returns its distance for separated shapes (> 0) and the nearest points of the two surfaces; for overlapping
// shapes it reports a negative value whose size depends on the solver (not the penetration depth).
// A plane is modelled as a large box (fcl_distance.cpp says why), valid for bodies within 10 m of the plane.
#include <Eigen/Core>
#include <memory>

#include "holotrack/geometry/shapes.hpp"

namespace holotrack::geometry {

// One body capsule of fixed length against one obstacle; the FCL objects are built once.
class FclDistance {
 public:
  FclDistance(const Shape& obstacle, double body_radius_m, double body_length_m);  // allocates
  ~FclDistance();
  FclDistance(FclDistance&&) noexcept;
  FclDistance& operator=(FclDistance&&) noexcept;
  // The body placed on the segment p-q (|q - p| is taken as the length given above).
  double distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Eigen::Vector3d* on_body_surface = nullptr,
                  Eigen::Vector3d* on_obstacle_surface = nullptr);

 private:
  struct Objects;
  std::unique_ptr<Objects> objects_;
};

// Convenience: builds the objects for this one query.
double fcl_body_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius_m, const Shape& obstacle,
                         Eigen::Vector3d* on_body_surface = nullptr, Eigen::Vector3d* on_obstacle_surface = nullptr);

}  // namespace holotrack::geometry
