#include "holotrack/task/obstacles.hpp"

#include <cmath>

#include "holotrack/error.hpp"

namespace holotrack::task {

std::string ObstacleSet::pair_name(int k) const {
  const std::size_t m = obstacles.size();
  return bodies[static_cast<std::size_t>(k) / m].name + "_" + obstacles[static_cast<std::size_t>(k) % m].name +
         "_distance_m";
}

void ObstacleSet::validate(const std::string& source) const {
  if (!(std::isfinite(min_distance_m) && min_distance_m >= 0.0))
    throw Error({source, 0, "obstacles.min_distance_m"},
                "expected a distance >= 0 m, got " + std::to_string(min_distance_m));
  if (!(std::isfinite(influence_distance_m) && influence_distance_m > min_distance_m))
    throw Error({source, 0, "obstacles.influence_distance_m"}, "expected an influence distance above min_distance_m (" +
                                                                   std::to_string(min_distance_m) + " m), got " +
                                                                   std::to_string(influence_distance_m));
  if (!(std::isfinite(damper_speed_mps) && damper_speed_mps > 0.0))
    throw Error({source, 0, "obstacles.damper_speed_mps"},
                "expected a speed > 0 m/s, got " + std::to_string(damper_speed_mps));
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
