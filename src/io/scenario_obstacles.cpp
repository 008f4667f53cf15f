// The scenario's obstacles section: static shapes, bodies of the arm as capsules between two points on the chain,
// and the distance-constraint settings (docs/scenario.md, docs/obstacles.md).
#include <map>

#include "holotrack/task/obstacle_fields.hpp"
#include "scenario_fields.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io::detail {
namespace {

double length(const YamlNode& node, const std::string& base) {
  const auto value = node.child_unit(length_keys(base));
  return value.node.as_number() * value.to_si;
}

Eigen::Vector3d point(const YamlNode& node, const std::string& base) {
  const auto value = node.child_unit(length_keys(base));
  return value.node.as_vector(3, value.to_si);
}

geometry::Shape read_shape(const YamlNode& item) {
  const auto sphere = item.find("sphere"), capsule = item.find("capsule"), plane = item.find("plane");
  if ((sphere ? 1 : 0) + (capsule ? 1 : 0) + (plane ? 1 : 0) != 1)
    item.fail("expected exactly one of sphere, capsule, plane");
  if (sphere) {
    sphere->check_keys({"center_m", "center_mm", "radius_m", "radius_mm"});
    geometry::Sphere s{point(*sphere, "center"), length(*sphere, "radius")};
    if (!(s.radius_m >= 0.0)) sphere->fail("expected a radius >= 0");
    return s;
  }
  if (capsule) {
    capsule->check_keys({"a_m", "a_mm", "b_m", "b_mm", "radius_m", "radius_mm"});
    geometry::Capsule c{point(*capsule, "a"), point(*capsule, "b"), length(*capsule, "radius")};
    if (!(c.radius_m >= 0.0)) capsule->fail("expected a radius >= 0");
    return c;
  }
  plane->check_keys({"normal", "point_m", "point_mm"});
  const YamlNode normal_node = plane->child("normal");
  const Eigen::Vector3d normal = normal_node.as_vector(3);
  if (!(normal.norm() > 1e-9)) normal_node.fail("expected a non-zero normal (pointing to the free side)");
  const Eigen::Vector3d unit = normal.normalized();
  return geometry::Plane{unit, unit.dot(point(*plane, "point"))};
}

model::PointOnLink read_body_point(const YamlNode& node, const model::Robot& robot, const std::string& name) {
  node.check_keys({"link", "frame", "offset_m", "offset_mm"});
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (const auto o = node.find_unit(length_keys("offset"))) offset = o->node.as_vector(3, o->to_si);
  const auto link = node.find("link"), frame = node.find("frame");
  if (link && frame) frame->fail("expected either link or frame, got both");
  model::PointOnLink out;
  if (link) {
    const std::string link_name = link->as_string();
    at_node(*link, [&] { out = robot.point_on_link(name, link_name, offset); });
  } else if (frame) {
    out = robot.point_on_frame(name, static_cast<int>(frame->as_integer(0, robot.dof())), offset);
  } else {
    node.fail("missing key: expected link (a link name) or frame (a joint frame index)");
  }
  return out;
}

}  // namespace

task::ObstacleSet read_obstacles(const YamlNode& node, const model::Robot& robot) {
  task::ObstacleSet out;
  if (node.is_null()) return out;
  node.check_keys(keys_of(task::obstacle_fields()));
  read_fields(node, task::obstacle_fields(), {}, out);
  validate_fields_at(node, task::obstacle_fields(), out, {});
  if (const auto problem = task::influence_distance_problem(out)) node.fail(*problem);

  std::map<std::string, int> names;
  auto unique = [&](const YamlNode& item, const std::string& name) {
    if (name.empty()) item.child("name").fail("expected a non-empty name");
    const auto [first, inserted] = names.emplace(name, item.line());
    if (!inserted)
      item.child("name").fail("expected unique names among shapes and bodies, got '" + name +
                              "' again (first at line " + std::to_string(first->second) + ")");
  };
  for (const auto& item : node.child("shapes").named_items()) {
    item.check_keys({"name", "sphere", "capsule", "plane"});
    task::Obstacle o{item.child("name").as_string(), read_shape(item)};
    unique(item, o.name);
    out.obstacles.push_back(std::move(o));
  }
  for (const auto& item : node.child("bodies").named_items()) {
    item.check_keys({"name", "from", "to", "radius_m", "radius_mm"});
    task::BodyCapsule b;
    b.name = item.child("name").as_string();
    unique(item, b.name);
    b.from = read_body_point(item.child("from"), robot, b.name + ".from");
    b.to = item.find("to") ? read_body_point(item.child("to"), robot, b.name + ".to") : b.from;
    b.radius_m = length(item, "radius");
    if (!(b.radius_m >= 0.0)) item.child_unit(length_keys("radius")).node.fail("expected a radius >= 0");
    out.bodies.push_back(std::move(b));
  }
  return out;
}

}  // namespace holotrack::io::detail
