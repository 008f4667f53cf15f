#pragma once
// Distance constraints (docs/obstacles.md): static obstacles, and bodies of the arm modelled as capsules between two
// points on the chain (the same point twice: a sphere). Every body is kept at least min_distance_m from every
// obstacle (the signed distance between the surfaces, geometry/shapes.hpp), one inequality per (body, obstacle) pair.
#include <string>
#include <vector>

#include "holotrack/geometry/shapes.hpp"
#include "holotrack/model/robot.hpp"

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
  // Throws holotrack::Error (source, key "obstacles...") on a non-positive radius, a zero plane normal, d_i <= d_s,
  // etc.
  void validate(const std::string& source) const;
};

}  // namespace holotrack::task
