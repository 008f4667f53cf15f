#include "holotrack/geometry/fcl_distance.hpp"

#include <Eigen/Geometry>
#include <fcl/narrowphase/distance.h>

namespace holotrack::geometry {
namespace {

constexpr double kPlaneBoxDepth_m = 10.0;

// An FCL capsule is centred on its frame's origin along z: the frame that places it on the segment p-q.
fcl::Transform3d segment_frame(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  fcl::Transform3d frame = fcl::Transform3d::Identity();
  frame.translation() = 0.5 * (p + q);
  const Eigen::Vector3d axis = q - p;
  if (axis.norm() > 0.0)
    frame.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return frame;
}

std::shared_ptr<fcl::CollisionGeometryd> capsule_geometry(double radius_m, double length_m) {
  if (length_m == 0.0) return std::make_shared<fcl::Sphered>(radius_m);
  return std::make_shared<fcl::Capsuled>(radius_m, length_m);
}

// FCL 0.7.0 (Debian 12) crashes on capsule-halfspace distances (its GJK path has no support function for the
// unbounded half-space: a null call in libccd's __ccdSupport). The half-space is therefore a 20 x 20 x 10 m box
// whose top face lies on the plane, re-centred under the body at each query.
fcl::Transform3d plane_box_pose(const Plane& plane, const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  const Eigen::Vector3d middle = 0.5 * (p + q);
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), plane.normal).toRotationMatrix();
  pose.translation() = middle - (plane.normal.dot(middle) - plane.offset_m + 0.5 * kPlaneBoxDepth_m) * plane.normal;
  return pose;
}

}  // namespace

struct FclDistance::Objects {
  Shape obstacle;
  fcl::CollisionObjectd body, other;
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
};

FclDistance::FclDistance(const Shape& obstacle, double body_radius_m, double body_length_m) {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  if (const auto* sphere = std::get_if<Sphere>(&obstacle)) {
    geometry = std::make_shared<fcl::Sphered>(sphere->radius_m);
    pose.translation() = sphere->center_m;
  } else if (const auto* capsule = std::get_if<Capsule>(&obstacle)) {
    geometry = capsule_geometry(capsule->radius_m, (capsule->b_m - capsule->a_m).norm());
    pose = segment_frame(capsule->a_m, capsule->b_m);
  } else {
    geometry = std::make_shared<fcl::Boxd>(20.0, 20.0, kPlaneBoxDepth_m);
  }
  objects_ = std::unique_ptr<Objects>(
      new Objects{obstacle, fcl::CollisionObjectd(capsule_geometry(body_radius_m, body_length_m)),
                  fcl::CollisionObjectd(geometry, pose), fcl::DistanceRequestd(), fcl::DistanceResultd()});
  objects_->request.enable_nearest_points = true;
  objects_->request.enable_signed_distance = true;
  objects_->request.gjk_solver_type =
      fcl::GST_INDEP;  // FCL's own GJK: 1e-6 m agreement where libccd's path is 2e-4 m off
  objects_->request.distance_tolerance = 1e-10;
}

FclDistance::~FclDistance() = default;
FclDistance::FclDistance(FclDistance&&) noexcept = default;
FclDistance& FclDistance::operator=(FclDistance&&) noexcept = default;

double FclDistance::distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, Eigen::Vector3d* on_body_surface,
                             Eigen::Vector3d* on_obstacle_surface) {
  Objects& o = *objects_;
  o.body.setTransform(segment_frame(p, q));
  o.body.computeAABB();
  if (const auto* plane = std::get_if<Plane>(&o.obstacle)) {
    o.other.setTransform(plane_box_pose(*plane, p, q));
    o.other.computeAABB();
  }
  o.result.clear();
  fcl::distance(&o.body, &o.other, o.request, o.result);
  if (on_body_surface) *on_body_surface = o.result.nearest_points[0];
  if (on_obstacle_surface) *on_obstacle_surface = o.result.nearest_points[1];
  return o.result.min_distance;
}

double fcl_body_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius_m, const Shape& obstacle,
                         Eigen::Vector3d* on_body_surface, Eigen::Vector3d* on_obstacle_surface) {
  FclDistance query(obstacle, radius_m, (q - p).norm());
  return query.distance(p, q, on_body_surface, on_obstacle_surface);
}

}  // namespace holotrack::geometry
