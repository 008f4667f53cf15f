// The scenario's obstacles section: static shapes, bodies of the arm as capsules between two points on the chain,
// and the distance-constraint settings (docs/scenario.md, docs/obstacles.md).
#include <map>

#include "holotrack/task/obstacle_fields.hpp"
#include "field_marks.hpp"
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

// A written normal this short is not normalised: kept ~0, task::shape_problem refuses it.
constexpr double kZeroNormal = 1e-9;

// One shape, its rule (task::shape_problem) applied at the node of the path it reports as soon as the values it
// needs are read: a plane's normal before its point.
geometry::Shape read_shape(const YamlNode& item) {
  const auto sphere = item.find("sphere"), capsule = item.find("capsule"), plane = item.find("plane");
  if ((sphere ? 1 : 0) + (capsule ? 1 : 0) + (plane ? 1 : 0) != 1)
    item.fail("expected exactly one of sphere, capsule, plane");
  FieldMarks marks;
  auto checked = [&](geometry::Shape shape) {
    if (const auto problem = task::shape_problem(shape)) marks.fail(*problem, item);
    return shape;
  };
  if (sphere) {
    sphere->check_keys({"center_m", "center_mm", "radius_m", "radius_mm"});
    marks.mark({{"sphere"}}, *sphere);
    return checked(geometry::Sphere{point(*sphere, "center"), length(*sphere, "radius")});
  }
  if (capsule) {
    capsule->check_keys({"a_m", "a_mm", "b_m", "b_mm", "radius_m", "radius_mm"});
    marks.mark({{"capsule"}}, *capsule);
    return checked(geometry::Capsule{point(*capsule, "a"), point(*capsule, "b"), length(*capsule, "radius")});
  }
  plane->check_keys({"normal", "point_m", "point_mm"});
  marks.mark({{"plane"}}, *plane);
  const YamlNode normal_node = plane->child("normal");
  marks.mark({{"plane"}, {"normal"}}, normal_node);
  const Eigen::Vector3d normal = normal_node.as_vector(3);
  const Eigen::Vector3d unit = normal.norm() > kZeroNormal ? normal.normalized() : normal;
  checked(geometry::Plane{unit, 0.0});  // the normal, before the point is read
  return checked(geometry::Plane{unit, unit.dot(point(*plane, "point"))});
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
    if (const auto bad = robot.link_problem(link_name)) link->fail(*bad);
    out = robot.point_on_link(name, link_name, offset);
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
    const auto radius = item.child_unit(length_keys("radius"));
    b.radius_m = radius.node.as_number() * radius.to_si;
    if (const auto problem = task::body_problem(b)) {
      FieldMarks marks;
      marks.mark({{"radius"}}, radius.node);
      marks.fail(*problem, item);
    }
    out.bodies.push_back(std::move(b));
  }
  return out;
}

}  // namespace holotrack::io::detail
