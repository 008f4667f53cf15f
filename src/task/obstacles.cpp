#include "holotrack/task/obstacles.hpp"

#include <cmath>

#include "holotrack/error.hpp"
#include "holotrack/task/obstacle_fields.hpp"

namespace holotrack::task {

std::string ObstacleSet::pair_name(int k) const {
  const std::size_t m = obstacles.size();
  return bodies[static_cast<std::size_t>(k) / m].name + "_" + obstacles[static_cast<std::size_t>(k) % m].name +
         "_distance_m";
}

void ObstacleSet::validate(const std::string& source) const {
  io::validate_fields(obstacle_fields(), *this, {}, source, "obstacles");
  if (const auto problem = influence_distance_problem(*this)) throw Error({source, 0, "obstacles"}, *problem);
  for (const auto& b : bodies)
    if (!(std::isfinite(b.radius_m) && b.radius_m >= 0.0))
      throw Error({source, 0, "obstacles.bodies." + b.name + ".radius_m"}, "expected a radius >= 0 m");
  for (const auto& o : obstacles) {
    const std::string key = "obstacles.shapes." + o.name;
    if (const auto* s = std::get_if<geometry::Sphere>(&o.shape)) {
      if (!(s->radius_m >= 0.0 && s->center_m.allFinite()))
        throw Error({source, 0, key}, "expected a finite centre and a radius >= 0 m");
    } else if (const auto* c = std::get_if<geometry::Capsule>(&o.shape)) {
      if (!(c->radius_m >= 0.0 && c->a_m.allFinite() && c->b_m.allFinite()))
        throw Error({source, 0, key}, "expected finite end points and a radius >= 0 m");
    } else {
      const auto& p = std::get<geometry::Plane>(o.shape);
      if (!(std::abs(p.normal.norm() - 1.0) < 1e-12 && std::isfinite(p.offset_m)))
        throw Error({source, 0, key}, "expected a unit normal and a finite offset");
    }
  }
}

}  // namespace holotrack::task
