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

std::optional<RuleProblem> shape_problem(const geometry::Shape& shape) {
  auto at = [](FieldPath path, std::string message) { return RuleProblem{std::move(path), std::move(message)}; };
  if (const auto* s = std::get_if<geometry::Sphere>(&shape)) {
    if (!(std::isfinite(s->radius_m) && s->radius_m >= 0.0)) return at({{"sphere"}}, "expected a radius >= 0");
    if (!s->center_m.allFinite()) return at({{"sphere"}}, "expected a finite centre");
  } else if (const auto* c = std::get_if<geometry::Capsule>(&shape)) {
    if (!(std::isfinite(c->radius_m) && c->radius_m >= 0.0)) return at({{"capsule"}}, "expected a radius >= 0");
    if (!(c->a_m.allFinite() && c->b_m.allFinite())) return at({{"capsule"}}, "expected finite end points");
  } else {
    const auto& p = std::get<geometry::Plane>(shape);
    if (!(p.normal.allFinite() && std::abs(p.normal.norm() - 1.0) < 1e-12))  // unit to rounding
      return at({{"plane"}, {"normal"}}, "expected a non-zero normal (pointing to the free side)");
    if (!std::isfinite(p.offset_m)) return at({{"plane"}}, "expected a finite offset");
  }
  return std::nullopt;
}

std::optional<RuleProblem> body_problem(const BodyCapsule& body) {
  if (std::isfinite(body.radius_m) && body.radius_m >= 0.0) return std::nullopt;
  return RuleProblem{{{"radius"}}, "expected a radius >= 0"};
}

std::optional<RuleProblem> ObstacleSet::first_problem() const {
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (auto problem = shape_problem(obstacles[i].shape)) {
      problem->path.insert(problem->path.begin(), FieldStep{"shapes", static_cast<int>(i)});
      return problem;
    }
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (auto problem = body_problem(bodies[i])) {
      problem->path.insert(problem->path.begin(), FieldStep{"bodies", static_cast<int>(i)});
      return problem;
    }
  return std::nullopt;
}

std::string ObstacleSet::key_of(const FieldPath& path) const {
  return "obstacles." + path_key(path, [this](const FieldStep& step) -> std::optional<std::string> {
           const auto i = static_cast<std::size_t>(step.index);
           if (step.member == "shapes" && i < obstacles.size()) return obstacles[i].name;
           if (step.member == "bodies" && i < bodies.size()) return bodies[i].name;
           return std::nullopt;
         });
}

void ObstacleSet::validate(const std::string& source) const {
  io::validate_fields(obstacle_fields(), *this, {}, source, "obstacles");
  if (const auto problem = influence_distance_problem(*this)) throw Error({source, 0, "obstacles"}, *problem);
  if (const auto problem = first_problem()) throw Error({source, 0, key_of(problem->path)}, problem->message);
}

}  // namespace holotrack::task
