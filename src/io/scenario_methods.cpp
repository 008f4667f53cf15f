// The scenario's methods section: one settings struct per method block, read and checked by its field table
// (control/settings.hpp).
#include <map>

#include "holotrack/control/settings_fields.hpp"
#include "holotrack/task/problem_rules.hpp"
#include "holotrack/task/task_fields.hpp"

#include "scenario_fields.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io::detail {
namespace {

using control::MethodKind;

const std::vector<std::string> kCommonKeys{"name", "type", "period_s"};

std::vector<std::string> method_keys(MethodKind kind) {
  switch (kind) {
    case MethodKind::Kc: return keys_of(control::kc_fields());
    case MethodKind::Qp: return keys_of(control::qp_fields());
    case MethodKind::Sqp: return keys_of(control::sqp_fields());
  }
  return {};
}

bool contains(const std::vector<std::string>& words, const std::string& w) {
  return std::find(words.begin(), words.end(), w) != words.end();
}

// A key of another method's settings, in this block: say so rather than only "unknown".
void refuse_foreign_keys(const YamlNode& block, MethodKind kind) {
  for (auto it = block.yaml().begin(); it != block.yaml().end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) continue;
    const std::string name = key.Scalar();
    if (contains(kCommonKeys, name) || contains(method_keys(kind), name)) continue;
    for (MethodKind other : {MethodKind::Kc, MethodKind::Qp, MethodKind::Sqp})
      if (other != kind && contains(method_keys(other), name))
        block.child(name).fail("'" + name + "' is a setting of " + control::to_string(other) + " methods, not of " +
                               control::to_string(kind) + " ones");
  }
}

// The parameters of the index terms: failed_joints (joint names) of null_space_manipulability, avoidance_point
// {link, offset_m | offset_mm} of avoidance. Each is required by its term and refused without it.
void read_index_parameters(const YamlNode& o, const model::Robot& robot, control::SqpObjectiveWeights& w) {
  const auto failed = o.find("failed_joints");
  if (w.null_space_manipulability > 0.0 && !failed)
    o.fail("expected failed_joints (a list of joint names) with null_space_manipulability");
  if (failed) {
    if (!(w.null_space_manipulability > 0.0))
      failed->fail("expected failed_joints only with null_space_manipulability > 0");
    if (!failed->is_sequence() || failed->items().empty()) failed->fail("expected a non-empty list of joint names");
    for (const auto& item : failed->items()) {
      const std::string name = item.as_string();
      const int index = robot.joint_index(name);
      if (index < 0) {
        std::string names;
        for (const auto& j : robot.joint_names()) names += (names.empty() ? "" : ", ") + j;
        item.fail("expected a joint of the chain (" + names + "), got '" + name + "'");
      }
      w.failed_joints.push_back(index);
    }
    if (static_cast<int>(w.failed_joints.size()) > robot.dof() - 3)
      failed->fail("expected at most " + std::to_string(robot.dof() - 3) +
                   " failed joints (n - 3: with more, the 3 position rows cannot be kept), got " +
                   std::to_string(w.failed_joints.size()));
  }
  const auto point = o.find("avoidance_point");
  if (w.avoidance > 0.0 && !point) o.fail("expected avoidance_point {link, offset_m} with avoidance");
  if (point) {
    if (!(w.avoidance > 0.0)) point->fail("expected avoidance_point only with avoidance > 0");
    point->expect_map();
    point->check_keys({"link", "offset_m", "offset_mm"});
    const auto link = point->child("link");
    w.avoidance_link = link.as_string();
    if (const auto offset = point->find_unit(length_keys("offset")))
      w.avoidance_offset_m = offset->node.as_vector(3, offset->to_si);
    if (const auto bad = robot.link_problem(w.avoidance_link)) link.fail(*bad);
  }
}

void read_objective(const YamlNode& o, const model::Robot& robot, control::SqpObjectiveWeights& w) {
  o.expect_map();
  o.check_keys(keys_of(control::sqp_objective_fields()));
  w = control::SqpObjectiveWeights{};
  w.thesis = 0.0;  // a term not named has weight 0
  read_fields(o, control::sqp_objective_fields(), {}, w);
  read_index_parameters(o, robot, w);
}

// The block's fields by its settings' table, then the table's rules at the nodes.
void read_settings(const YamlNode& block, const model::Robot& robot, int task_rows, control::MethodSpec& spec) {
  const FieldContext context{task_rows, robot.dof()};
  switch (spec.kind) {
    case MethodKind::Kc:
      read_fields(block, control::kc_fields(), context, spec.kc);
      validate_fields_at(block, control::kc_fields(), spec.kc, context);
      break;
    case MethodKind::Qp:
      read_fields(block, control::qp_fields(), context, spec.qp);
      validate_fields_at(block, control::qp_fields(), spec.qp, context);
      break;
    case MethodKind::Sqp:
      read_fields(block, control::sqp_fields(), context, spec.sqp);
      validate_fields_at(block, control::sqp_fields(), spec.sqp, context);
      if (const auto o = block.find("objective")) {
        read_objective(*o, robot, spec.sqp.objective);
        validate_fields_at(*o, control::sqp_objective_fields(), spec.sqp.objective, context);
      }
      break;
  }
}

}  // namespace

std::vector<control::MethodSpec> read_methods(const YamlNode& methods, int task_rows, const model::Robot& robot) {
  std::vector<control::MethodSpec> out;
  if (methods.is_null()) return out;
  std::map<std::string, int> lines;
  for (const auto& item : methods.named_items()) {
    item.expect_map();
    control::MethodSpec spec;
    spec.kind = item.child("type").as_enum<MethodKind>(
        {{"kc", MethodKind::Kc}, {"qp", MethodKind::Qp}, {"sqp", MethodKind::Sqp}});
    refuse_foreign_keys(item, spec.kind);
    std::vector<std::string> known = kCommonKeys;
    const std::vector<std::string> own = method_keys(spec.kind);
    known.insert(known.end(), own.begin(), own.end());
    item.check_keys(known);

    const auto name = item.find("name");
    spec.label = name ? name->as_string() : control::to_string(spec.kind);
    if (spec.label.empty()) name->fail("expected a non-empty method name");
    const auto [first, inserted] = lines.emplace(spec.label, item.line());
    if (!inserted)
      (name ? *name : item)
          .fail("expected unique method names, got '" + spec.label + "' again (first at line " +
                std::to_string(first->second) + ")" + (name ? "" : "; give each block a name"));
    const YamlNode block = item.renamed("methods." + spec.label);

    if (const auto period = block.find("period_s")) {
      spec.period_s = period->as_number();
      if (const auto bad = task::period_range().problem(*spec.period_s)) period->fail(*bad);
    }
    read_settings(block, robot, task_rows, spec);
    out.push_back(std::move(spec));
  }
  return out;
}

}  // namespace holotrack::io::detail
