#include "holotrack/geometry/fcl_distance.hpp"

#include <Eigen/Geometry>
#include <fcl/narrowphase/distance.h>

#include <memory>

namespace holotrack::geometry {
namespace {

// A capsule of FCL is centred on its frame's origin along z: place it on the segment p-q.
fcl::Transform3d segment_frame(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  fcl::Transform3d frame = fcl::Transform3d::Identity();
  frame.translation() = 0.5 * (p + q);
  const Eigen::Vector3d axis = q - p;
  if (axis.norm() > 0.0) frame.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return frame;
}

std::shared_ptr<fcl::CollisionGeometryd> body_geometry(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double r) {
  const double length = (q - p).norm();
  if (length == 0.0) return std::make_shared<fcl::Sphered>(r);
  return std::make_shared<fcl::Capsuled>(r, length);
}

}  // namespace

double fcl_body_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius_m, const Shape& obstacle,
                         Eigen::Vector3d* on_body_surface, Eigen::Vector3d* on_obstacle_surface) {
  fcl::CollisionObjectd body(body_geometry(p, q, radius_m), segment_frame(p, q));
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  if (const auto* sphere = std::get_if<Sphere>(&obstacle)) {
    geometry = std::make_shared<fcl::Sphered>(sphere->radius_m);
    pose.translation() = sphere->center_m;
  } else if (const auto* capsule = std::get_if<Capsule>(&obstacle)) {
    geometry = body_geometry(capsule->a_m, capsule->b_m, capsule->radius_m);
    pose = segment_frame(capsule->a_m, capsule->b_m);
  } else {
    // FCL 0.7.0 (Debian 12) crashes on capsule-halfspace distances (its libccd GJK path has no support function for
    // the unbounded half-space: a null call in __ccdSupport). The half-space is therefore a 20 x 20 x 10 m box whose
    // top face lies on the plane, centred under the body: the same distance for bodies within 10 m of that centre.
    const Plane& plane = std::get<Plane>(obstacle);
    const double depth_m = 10.0;
    geometry = std::make_shared<fcl::Boxd>(20.0, 20.0, depth_m);
    const Eigen::Vector3d middle = 0.5 * (p + q);
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), plane.normal).toRotationMatrix();
    pose.translation() = middle - (plane.normal.dot(middle) - plane.offset_m + 0.5 * depth_m) * plane.normal;
  }
  fcl::CollisionObjectd other(geometry, pose);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = true;
  request.gjk_solver_type = fcl::GST_INDEP;  // FCL's own GJK/EPA: tighter than the libccd path at equal tolerance
  request.distance_tolerance = 1e-10;
  fcl::DistanceResultd result;
  fcl::distance(&body, &other, request, result);
  if (on_body_surface) *on_body_surface = result.nearest_points[0];
  if (on_obstacle_surface) *on_obstacle_surface = result.nearest_points[1];
  return result.min_distance;
}

}  // namespace holotrack::geometry
