#pragma once
// Distance constraints (docs/obstacles.md): static obstacles, and bodies of the arm modelled as capsules between two
// points on the chain (the same point twice: a sphere). Every body is kept at least min_distance_m from every
// obstacle (the signed distance between the surfaces, geometry/shapes.hpp), one inequality per (body, obstacle) pair.
#include <optional>
#include <string>
#include <vector>

#include "holotrack/geometry/shapes.hpp"
#include "holotrack/model/robot.hpp"
#include "holotrack/task/problem_rules.hpp"

namespace holotrack::task {

struct Obstacle {
  std::string name;
  geometry::Shape shape;  // base frame
};

struct BodyCapsule {
  std::string name;
  model::PointOnLink from, to;  // the axis segment; from == to: a sphere
  double radius_m = 0.0;
};

struct ObstacleSet {
  std::vector<Obstacle> obstacles;
  std::vector<BodyCapsule> bodies;
  double min_distance_m = 0.02;        // d_s: the distance the constraints keep (SQP: d(theta + uT) >= d_s)
  double influence_distance_m = 0.10;  // d_i: QP velocity damper active below it (> d_s)
  double damper_speed_mps = 0.1;       // xi: QP velocity damper d' >= -xi (d - d_s) / (d_i - d_s)
  bool enforce = true;                 // false: distances are computed and logged only (any method)

  int pairs() const { return static_cast<int>(obstacles.size() * bodies.size()); }
  bool empty() const { return pairs() == 0; }
  bool constrains() const { return enforce && !empty(); }  // the controllers must keep the distances
  // Pair k = body k / obstacles.size(), obstacle k % obstacles.size(); its log column "<body>_<obstacle>_distance_m".
  std::string pair_name(int k) const;
  // The first shape or body that breaks its rule (shape_problem, body_problem), with its path: shapes[i].sphere,
  // bodies[i].radius, ... The scalar settings are obstacle_fields()' (task/obstacle_fields.hpp).
  std::optional<RuleProblem> first_problem() const;
  // The path as an Error key below "obstacles", items by name ("obstacles.shapes.wall.plane.normal").
  std::string key_of(const FieldPath& path) const;
  // Throws holotrack::Error (source, key "obstacles...") for the field table's rules, d_i <= d_s, first_problem().
  void validate(const std::string& source) const;
};

// A shape's rule: a radius >= 0 and finite points (path sphere | capsule), a unit normal (plane.normal: a normal
// that was ~0 cannot be made one) and a finite offset (plane); nullopt when it holds.
std::optional<RuleProblem> shape_problem(const geometry::Shape& shape);
// A body's radius >= 0 (path radius).
std::optional<RuleProblem> body_problem(const BodyCapsule& body);

}  // namespace holotrack::task
