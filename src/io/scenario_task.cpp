// The scenario's task section: sampling period, duration, the desired tip trajectory and the constraints.
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/task/constraint_fields.hpp"
#include "holotrack/task/problem_rules.hpp"
#include "holotrack/task/remote_centre_fields.hpp"
#include "holotrack/task/task_fields.hpp"
#include "holotrack/task/waypoint_trajectory.hpp"
#include "field_marks.hpp"
#include "scenario_fields.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io::detail {
namespace {

// Warn when the desired start is this far from FK(theta(0)): below it the gap is rounding of the written points.
constexpr double kStartGapWarning_m = 1e-4;
// Warn when w_b or w_r at the start is below this: a singular start (the indexes are volumes of Jacobians whose
// columns are ~0.1-1 m long on an arm, so 1e-10 is many orders below any regular configuration).
constexpr double kSingularIndex = 1e-10;

enum class TrajectoryType { Thesis49, Thesis415, Sinusoids, Waypoints };

std::string millimetres(const Eigen::Vector3d& p_m) {
  std::string out = "(";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + std::string
  out +=
      format_number(1e3 * p_m.x(), 5) + ", " + format_number(1e3 * p_m.y(), 5) + ", " + format_number(1e3 * p_m.z(), 5);
  out += ") mm";
  return out;
}

std::shared_ptr<const task::Trajectory> read_sinusoids(const YamlNode& node, const Eigen::Vector3d& start_m) {
  task::SinusoidPath path = read_sinusoid_path(node, task::PathQuantity::Position);
  return std::make_shared<task::SinusoidTrajectory>(start_m, path.offset, std::move(path.terms));
}

std::shared_ptr<const task::Trajectory> read_waypoints(const YamlNode& node, const std::string& folder,
                                                       const Eigen::Vector3d& start_m,
                                                       std::vector<std::string>& warnings) {
  const auto& fields = task::waypoint_path_fields(task::PathQuantity::Position);
  node.check_keys(keys_of(fields, {"type"}));
  const auto points = find_field(node, fields[0]);
  const auto file = node.find("file");
  if (points && file) file->fail("expected either " + points->node.key() + " or file, got both");
  if (!points && !file) node.fail("missing key: expected points_m, points_mm or file");
  task::WaypointPath path;
  read_fields(node, fields, FieldContext{}, path);

  std::vector<task::Waypoint> waypoints;
  if (points) {
    waypoints = read_waypoint_rows(points->node, points->to_si, "[t_s, x, y, z]");
  } else {
    std::filesystem::path csv_path = file->as_string();
    if (csv_path.is_relative()) csv_path = std::filesystem::path(folder) / csv_path;
    const std::string csv = csv_path.lexically_normal().string();
    if (!std::ifstream(csv)) file->fail("cannot read the waypoint file '" + csv + "'");
    waypoints = read_waypoints_csv(csv);  // its errors name the CSV file and line
  }
  const Eigen::Vector3d origin = path.relative ? start_m : Eigen::Vector3d::Zero();
  // Both readers checked the trajectory's rules (at least one point, times increasing) at the row or CSV line.
  const auto trajectory = std::make_shared<task::WaypointTrajectory>(waypoints, origin);

  const Eigen::Vector3d gap = trajectory->position_m(0.0) - start_m;
  if (gap.norm() > kStartGapWarning_m)
    warnings.push_back(node.key() + ": the desired position at t = 0, " + millimetres(trajectory->position_m(0.0)) +
                       ", is " + format_number(1e3 * gap.norm(), 4) +
                       " mm from the start tip position FK(theta(0)) = " + millimetres(start_m) +
                       (path.relative ? " (relative waypoints: the first should be [t, 0, 0, 0])" : ""));
  return trajectory;
}

std::shared_ptr<const task::Trajectory> read_trajectory(const YamlNode& node, const std::string& folder,
                                                        const Eigen::Vector3d& start_m,
                                                        std::vector<std::string>& warnings) {
  node.expect_map();
  const auto type = node.child("type").as_enum<TrajectoryType>({{"thesis_4_9", TrajectoryType::Thesis49},
                                                                {"thesis_4_15", TrajectoryType::Thesis415},
                                                                {"sinusoids", TrajectoryType::Sinusoids},
                                                                {"waypoints", TrajectoryType::Waypoints}});
  switch (type) {
    case TrajectoryType::Thesis49:
      node.check_keys({"type"});
      return std::make_shared<task::SinusoidTrajectory>(task::SinusoidTrajectory::thesis_4_9(start_m));  // eq 4.9
    case TrajectoryType::Thesis415:
      node.check_keys({"type"});
      return std::make_shared<task::SinusoidTrajectory>(task::SinusoidTrajectory::thesis_4_15(start_m));  // eq 4.15
    case TrajectoryType::Sinusoids: return read_sinusoids(node, start_m);
    case TrajectoryType::Waypoints: return read_waypoints(node, folder, start_m, warnings);
  }
  node.fail("unknown trajectory type");
}

// One entry of task.constraints, the index-th: its nodes marked under constraints[index], its rules (thesis 2.5)
// applied as soon as it is read.
task::HolonomicConstraint read_constraint(const YamlNode& item, const model::Robot& robot, bool position_only,
                                          int index, FieldMarks& marks) {
  const task::FieldPath at{{"constraints", index}};
  marks.mark(at, item);
  item.check_keys({"name", "link", "frame", "offset_m", "offset_mm", "rows", "vd"});
  task::HolonomicConstraint c;
  c.name = item.child("name").as_string();
  if (c.name.empty()) item.child("name").fail("expected a non-empty name");
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (const auto o = item.find_unit(length_keys("offset"))) offset = o->node.as_vector(3, o->to_si);
  const auto link = item.find("link"), frame = item.find("frame");
  if (link && frame) frame->fail("expected either link or frame, got both");
  if (link) {
    const std::string link_name = link->as_string();
    if (const auto bad = robot.link_problem(link_name)) link->fail(*bad);
    c.point = robot.point_on_link(c.name, link_name, offset);
  } else if (frame) {
    const int f = static_cast<int>(frame->as_integer(0, robot.dof()));
    c.point = robot.point_on_frame(c.name, f, offset);
  } else {
    item.fail("missing key: expected link (a link name) or frame (a joint frame index)");
  }
  marks.mark(under(at, {{"point"}}), link ? *link : *frame);

  const YamlNode rows = item.child("rows");
  const auto row_items = rows.items();
  if (row_items.empty()) rows.fail("expected at least one row of D, got none");
  marks.mark(under(at, {{"D"}}), rows);
  c.D.resize(static_cast<Eigen::Index>(row_items.size()), 6);
  for (std::size_t r = 0; r < row_items.size(); ++r) {
    c.D.row(static_cast<Eigen::Index>(r)) = row_items[r].as_vector(6).transpose();
    marks.mark(under(at, {{"D", static_cast<int>(r)}}), row_items[r]);
  }

  const int m = c.rows();
  c.vd = task::ConstraintVelocity::zero(m);  // scleronomic unless vd says otherwise (eq 2.36)
  if (const auto vd = item.find("vd")) {
    marks.mark(under(at, {{"vd"}}), *vd);
    vd->check_keys(keys_of(task::constraint_velocity_fields()));
    if (const auto v = vd->find("offset")) c.vd.offset = v->as_vector(m);
    if (const auto v = vd->find("amplitude")) c.vd.amplitude = v->as_vector(m);
    read_fields(*vd, task::constraint_velocity_fields(), {}, c.vd);  // omega_radps, phase_rad | phase_deg
  }
  if (const auto problem = task::constraint_problem(c, position_only))  // thesis 2.5
    marks.fail({under(at, problem->path), problem->message}, item);
  return c;
}

// w_b (eq 2.68) and w_r (eq 2.69) at theta(0): a start on a singularity is legal but worth knowing.
void warn_singular_start(const YamlNode& item, const task::TrackingProblem& problem, const kinematics::Workspace& ws,
                         std::vector<std::string>& warnings) {
  const auto& c = problem.constraints.back();
  if (c.rows() >= problem.dof()) return;  // refused by the problem's validation
  manipulability::ConstrainedJacobian indexes(*problem.robot, problem.tip, c, problem.position_only);
  indexes.compute(ws, false);
  for (const auto& [name, value] : {std::pair<const char*, double>{"w_b", indexes.w_b()}, {"w_r", indexes.w_r()}})
    if (value < kSingularIndex)
      warnings.push_back(
          item.key() + ": " + name + " = " + format_number(value, 3) +
          " at the start configuration, which is singular for this constraint" +
          (std::string(name) == "w_b" ? " (the position Jacobian of F_b over joints 1..b loses rank)" : ""));
}

// task.remote_centre: the tool shaft [shaft_start, shaft_end] on one link and the trocar it must pass through,
// given in the base frame or as the distance along the shaft from shaft_start at the start configuration.
task::RemoteCentre read_remote_centre(const YamlNode& node, const model::Robot& robot,
                                      const kinematics::Workspace& start, std::vector<std::string>& warnings,
                                      FieldMarks& marks) {
  node.expect_map();
  marks.mark({{"remote_centre"}}, node);
  node.check_keys(keys_of(task::remote_centre_fields()));
  task::RemoteCentre rcm;
  if (const auto name = node.find("name")) rcm.name = name->as_string();
  const auto start_unit = node.child_unit(length_keys("shaft_start"));
  const auto end_unit = node.child_unit(length_keys("shaft_end"));
  const Eigen::Vector3d p1 = start_unit.node.as_vector(3, start_unit.to_si),
                        p2 = end_unit.node.as_vector(3, end_unit.to_si);
  marks.mark({{"remote_centre"}, {"shaft_start"}}, start_unit.node);
  marks.mark({{"remote_centre"}, {"shaft_end"}}, end_unit.node);
  const auto link = node.find("link"), frame = node.find("frame");
  if (link && frame) frame->fail("expected either link or frame, got both");
  if (link) {
    if (const auto bad = robot.link_problem(link->as_string())) link->fail(*bad);
    rcm.shaft_start = robot.point_on_link(rcm.name + "_shaft_start", link->as_string(), p1);
    rcm.shaft_end = robot.point_on_link(rcm.name + "_shaft_end", link->as_string(), p2);
  } else if (frame) {
    const int f = static_cast<int>(frame->as_integer(0, robot.dof()));
    rcm.shaft_start = robot.point_on_frame(rcm.name + "_shaft_start", f, p1);
    rcm.shaft_end = robot.point_on_frame(rcm.name + "_shaft_end", f, p2);
  } else {
    node.fail("missing key: expected link (the tool's link name) or frame (a joint frame index)");
  }
  if (const auto problem = task::shaft_problem(rcm))  // before the trocar, which may be given along the shaft
    marks.fail({under({{"remote_centre"}}, problem->path), problem->message}, node);
  const double length = (p2 - p1).norm();
  const Eigen::Vector3d start_p1 = kinematics::point_position_m(start, rcm.shaft_start);
  const Eigen::Vector3d start_p2 = kinematics::point_position_m(start, rcm.shaft_end);
  const auto trocar = node.find_unit(length_keys("trocar"));
  const auto along = node.find_unit(length_keys("trocar_along_shaft"));
  if (trocar && along)
    along->node.fail("expected either " + trocar->node.key() + " or " + along->node.key() + ", got both");
  if (trocar) {
    rcm.trocar_m = trocar->node.as_vector(3, trocar->to_si);
  } else if (along) {
    const double d = along->node.as_number() * along->to_si;
    if (!(d >= 0.0 && d <= length))
      along->node.fail("expected a distance in [0, " + format_number(length) + "] m along the shaft, got " +
                       format_number(d));
    rcm.trocar_m = start_p1 + d * (start_p2 - start_p1).normalized();
  } else {
    node.fail("missing key: expected trocar_m|trocar_mm (base frame) or trocar_along_shaft_m|_mm");
  }
  // Off the shaft at the start: the first steps will pull the shaft onto the trocar.
  const Eigen::Vector3d s = (start_p2 - start_p1).normalized(), r = rcm.trocar_m - start_p1;
  const double gap = (r - std::clamp(s.dot(r), 0.0, length) * s).norm();
  if (gap > kStartGapWarning_m)
    warnings.push_back(node.key() + ": the trocar is " + format_number(1e3 * gap, 4) +
                       " mm from the tool shaft at the start configuration");
  return rcm;
}

}  // namespace

void read_task(const YamlNode& task_node, const std::string& folder, Scenario& out, FieldMarks& marks) {
  task_node.check_keys(keys_of(task::task_fields()));
  task::TrackingProblem& problem = out.problem;

  task::TaskSettings settings;  // period_s, duration_s, position_only, constraint_feedback_per_s, each checked
  read_checked_fields(task_node, task::task_fields(), {}, settings);
  problem.apply(settings);
  out.duration_s = settings.duration_s;
  for (const auto& f : task::task_fields())
    if (const auto found = find_field(task_node, f)) marks.mark({{f.si_key()}}, found->node);
  if (problem.period_s > out.duration_s)
    out.warnings.push_back(task_node.child("period_s").key() + ": the period " + format_number(problem.period_s) +
                           " s is longer than the duration " + format_number(out.duration_s) + " s");

  // p(0) = FK(theta(0)) (eqs 4.9, 4.15): every trajectory is placed relative to the start tip position.
  kinematics::Workspace ws(*problem.robot);
  kinematics::compute_forward(*problem.robot, out.start_q, ws);
  const Eigen::Vector3d start_m = kinematics::point_position_m(ws, problem.tip);
  problem.trajectory = read_trajectory(task_node.child("trajectory"), folder, start_m, out.warnings);
  problem.orientation_rpy = nullptr;
  if (const auto orientation = task_node.find("orientation"); orientation && !orientation->is_null()) {
    // Marked above: a position-only task refuses it (TrackingProblem's rules).
    const Eigen::Vector3d start_rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(ws, problem.tip));
    problem.orientation_rpy = read_orientation(*orientation, start_rpy, out.duration_s, problem.period_s);
  }

  problem.constraints.clear();
  if (const auto constraints = task_node.find("constraints")) {
    if (!constraints->is_null()) {
      std::map<std::string, int> lines;
      for (const auto& item : constraints->named_items()) {
        item.expect_map();
        const int index = static_cast<int>(problem.constraints.size());
        problem.constraints.push_back(read_constraint(item, *problem.robot, problem.position_only, index, marks));
        const auto [first, inserted] = lines.emplace(problem.constraints.back().name, item.line());
        if (!inserted)
          item.child("name").fail("expected unique constraint names, got '" + first->first + "' again (first at line " +
                                  std::to_string(first->second) + ")");
        warn_singular_start(item, problem, ws, out.warnings);
      }
    }
  }
  problem.remote_centre.reset();
  if (const auto rcm = task_node.find("remote_centre"))
    if (!rcm->is_null()) problem.remote_centre = read_remote_centre(*rcm, *problem.robot, ws, out.warnings, marks);
}

}  // namespace holotrack::io::detail
