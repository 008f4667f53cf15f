// The scenario's model and start sections: the robot from its URDF, limit overrides, the tip, theta(0).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "holotrack/model/urdf.hpp"
#include "field_marks.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io::detail {
namespace {

const char* unit_of(const model::Robot& robot, int i) {
  return robot.joint(i).type == model::JointType::Prismatic ? "m" : "rad";
}

std::string amount(const model::Robot& robot, int i, double value) {
  std::string out = format_number(value) + " " + unit_of(robot, i);
  if (robot.joint(i).type == model::JointType::Revolute)
    out += " (" + format_number(value * 180.0 / std::numbers::pi, 4) + " deg)";
  return out;
}

model::Robot load_robot(const YamlNode& model, const std::string& urdf_path) {
  const YamlNode urdf = model.child("urdf");
  std::error_code ec;
  if (!std::filesystem::exists(urdf_path, ec)) urdf.fail("no URDF file at '" + urdf_path + "'");
  if (std::filesystem::is_directory(urdf_path, ec))
    urdf.fail("expected a URDF file, got the folder '" + urdf_path + "'");
  if (!std::ifstream(urdf_path)) urdf.fail("cannot read the URDF file '" + urdf_path + "'");

  model::ChainSelection chain;
  const auto base = model.find("base_link"), tip = model.find("tip_link");
  if (base) chain.base_link = base->as_string();
  if (tip) chain.tip_link = tip->as_string();
  model::UrdfChain loaded = model::load_urdf_chain(urdf_path, chain);
  if (!loaded.problem) return std::move(*loaded.robot);
  // A link name the URDF lacks, or a tip not below the base, is the scenario's mistake: report it there.
  using Rule = model::ChainProblem::Rule;
  const model::ChainProblem& bad = *loaded.problem;
  const auto& given = bad.rule == Rule::NoBaseLink ? base : tip;
  if (given && bad.rule != Rule::TipNotBelowBase) given->fail(bad.message + " '" + urdf_path + "'");
  if (given) given->fail(bad.message + " (" + format_error(bad.where, "see the URDF") + ")");
  throw Error(bad.where, bad.message);
}

// The limits with the scenario's overrides, refused (model::limits_problem) at the item of the joint that breaks a
// rule: only a value given here can, as the URDF's limits passed the same rules when the robot was built.
model::JointLimits read_limits(const YamlNode& limits, const model::Robot& robot) {
  limits.check_keys({"position_lower_rad", "position_lower_deg", "position_upper_rad", "position_upper_deg",
                     "velocity_max_radps", "velocity_max_degps"});
  const int n = robot.dof();
  model::JointLimits out = robot.limits();
  const auto lower = limits.find_unit(angle_keys("position_lower"));
  const auto upper = limits.find_unit(angle_keys("position_upper"));
  const auto velocity =
      limits.find_unit({{"velocity_max_radps", 1.0}, {"velocity_max_degps", std::numbers::pi / 180.0}});
  for (const auto* given : {&lower, &upper, &velocity}) {
    if (*given && (*given)->to_si != 1.0) require_revolute((*given)->node, robot, "degrees");
  }
  if (lower) out.position_lower = lower->node.as_vector(n, lower->to_si);
  if (upper) out.position_upper = upper->node.as_vector(n, upper->to_si);
  if (velocity) out.velocity_max = velocity->node.as_vector(n, velocity->to_si);
  const auto bad = model::limits_problem(out, n);
  if (!bad) return out;
  const int i = bad->joint;
  auto item = [i](const YamlNode& list) { return list.items()[static_cast<std::size_t>(i)]; };
  using Rule = model::LimitsProblem::Rule;
  if (bad->rule == Rule::Velocity && velocity) item(velocity->node).fail(bad->message);
  if (bad->rule == Rule::Order && (lower || upper))  // the rule's text with the joint's name and units
    item(lower ? lower->node : upper->node)
        .fail("expected lower <= upper for " + joint_label(robot, i) + ", got lower " +
              amount(robot, i, out.position_lower[i]) + " > upper " + amount(robot, i, out.position_upper[i]));
  limits.fail(bad->message);
}

}  // namespace

std::string joint_label(const model::Robot& robot, int i) {
  return "joint " + std::to_string(i + 1) + " '" + robot.joint(i).name + "'";
}

void require_revolute(const YamlNode& node, const model::Robot& robot, const std::string& what) {
  for (int i = 0; i < robot.dof(); ++i)
    if (robot.joint(i).type == model::JointType::Prismatic)
      node.fail("expected the _rad form: " + joint_label(robot, i) + " is prismatic (its values are metres), so " +
                what + " do not apply");
}

ModelSection read_model(const YamlNode& model, const std::string& folder, FieldMarks& marks) {
  model.check_keys({"urdf", "base_link", "tip_link", "tool_offset_m", "tool_offset_mm", "limits"});
  std::filesystem::path path = model.child("urdf").as_string();
  if (path.is_relative()) path = std::filesystem::path(folder) / path;
  ModelSection out;
  out.urdf_path = path.lexically_normal().string();

  model::Robot robot = load_robot(model, out.urdf_path);
  marks.mark({{"limits"}, {"velocity_max"}}, model.child("urdf"), "; give model.limits.velocity_max_radps");
  if (const auto limits = model.find("limits")) {
    if (const auto v = limits->find_unit({{"velocity_max_radps", 1.0}, {"velocity_max_degps", 1.0}}))
      marks.mark({{"limits"}, {"velocity_max"}}, v->node);
    robot = robot.with_limits(read_limits(*limits, robot));
  }
  Eigen::Vector3d tool = Eigen::Vector3d::Zero();
  if (const auto offset = model.find_unit(length_keys("tool_offset"))) tool = offset->node.as_vector(3, offset->to_si);
  out.tip = robot.point_on_link("tip", robot.tip_link(), tool);  // eq 4.8: F_e on the tip link
  out.robot = std::make_shared<const model::Robot>(std::move(robot));
  return out;
}

Eigen::VectorXd read_start(const YamlNode& start, const model::Robot& robot) {
  start.check_keys({"q_rad", "q_deg"});
  const auto q = start.child_unit(angle_keys("q"));
  if (q.to_si != 1.0) require_revolute(q.node, robot, "degrees");
  const Eigen::VectorXd theta = q.node.as_vector(robot.dof(), q.to_si);
  const auto items = q.node.items();
  const auto& limits = robot.limits();
  for (int i = 0; i < robot.dof(); ++i) {
    const double lo = limits.position_lower[i], hi = limits.position_upper[i];
    if (theta[i] < lo)
      items[static_cast<std::size_t>(i)].fail(
          "expected a start inside the joint limits: " + joint_label(robot, i) + " at " + amount(robot, i, theta[i]) +
          " is " + amount(robot, i, lo - theta[i]) + " below its lower limit " + amount(robot, i, lo));
    if (theta[i] > hi)
      items[static_cast<std::size_t>(i)].fail(
          "expected a start inside the joint limits: " + joint_label(robot, i) + " at " + amount(robot, i, theta[i]) +
          " is " + amount(robot, i, theta[i] - hi) + " above its upper limit " + amount(robot, i, hi));
  }
  return theta;
}

}  // namespace holotrack::io::detail
