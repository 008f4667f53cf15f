// load_scenario: the file, its overrides, then each section in order (docs/scenario.md).
#include "holotrack/io/scenario.hpp"

#include <filesystem>

#include "holotrack/control/kinematic_control.hpp"

#include "field_marks.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io {

const char* to_string(PlantKind kind) {
  switch (kind) {
    case PlantKind::Ideal: return "ideal";
    case PlantKind::Kinematic: return "kinematic";
    case PlantKind::Mujoco: return "mujoco";
  }
  return "unknown";
}

task::TrackingProblem Scenario::problem_for(const control::MethodSpec& method) const {
  task::TrackingProblem out = problem;
  if (method.period_s) out.period_s = *method.period_s;
  return out;
}

std::pair<std::string, std::string> parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error({"", 0, "--set"}, "expected dotted.key=value (e.g. task.period_s=0.012), got '" + text + "'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace {

// TrackingProblem's rules report the field path of the value they refuse: the error goes where that value was read
// (the task section applies the constraints' and the shaft's rules as it reads them, and the period's and the
// feedback gain's at their nodes). Obstacles are checked by their section.
void validate_problem(const Scenario& s, const YamlNode& root, const detail::FieldMarks& marks) {
  if (const auto problem = s.problem.first_problem()) marks.fail(*problem, root);
}

// What a method cannot take of the task (KC: constraints on one link only) is refused at the method's type, naming
// the task key it conflicts with.
void check_method_support(const Scenario& s, const YamlNode& root) {
  const auto methods = root.find("methods");
  if (!methods) return;
  const auto items = methods->items();
  for (std::size_t i = 0; i < s.methods.size() && i < items.size(); ++i) {
    const auto& method = s.methods[i];
    if (method.kind != control::MethodKind::Kc) continue;
    if (const auto bad = control::KinematicControl::support_problem(s.problem, method.kc)) {
      const std::string key = s.problem.key_of(bad->path);  // a task key, or the top-level obstacles section
      const bool top_level = bad->path.front().member == "obstacles";
      items[i]
          .renamed("methods." + method.label)
          .child("type")
          .fail(bad->message + " (" + (top_level ? key : "task." + key) + ")");
    }
  }
}

// An SQP block whose program is too large for the stack-packed products (control::kAllocationFreeVariables) runs, but
// its steps may allocate: a warning at its horizon key.
void warn_allocating_programs(Scenario& s) {
  for (const auto& method : s.methods) {
    const int variables = method.sqp.horizon * s.problem.dof();
    if (method.kind != control::MethodKind::Sqp || method.sqp.backend != control::SqpBackend::Own ||
        variables <= control::kAllocationFreeVariables)
      continue;
    s.warnings.push_back("methods." + method.label + ".horizon: N x dof = " + std::to_string(variables) +
                         " variables, more than the " + std::to_string(control::kAllocationFreeVariables) +
                         " for which its matrix products are sure to fit on the stack: its control steps may "
                         "allocate (docs/architecture.md)");
  }
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides) {
  YamlDocument doc = parse_yaml_file(path);
  apply_overrides(doc, overrides);
  const YamlNode root = YamlNode::root(doc);
  if (root.is_null()) root.fail("expected a mapping of scenario keys, got an empty document");
  root.check_keys({"name", "description", "model", "start", "task", "obstacles", "plant", "methods"});

  Scenario s;
  s.source = path;
  const std::filesystem::path file(path);
  const std::string folder = file.has_parent_path() ? file.parent_path().string() : std::string(".");
  s.name = root.find("name") ? root.child("name").as_string() : file.stem().string();
  if (const auto d = root.find("description")) s.description = d->is_null() ? "" : d->as_string();

  detail::FieldMarks marks;
  detail::ModelSection model = detail::read_model(root.child("model"), folder, marks);
  s.urdf_path = model.urdf_path;
  s.problem.robot = model.robot;
  s.problem.tip = model.tip;
  s.start_q = detail::read_start(root.child("start"), *model.robot);
  detail::read_task(root.child("task"), folder, s, marks);
  if (const auto obstacles = root.find("obstacles"))
    s.problem.obstacles = detail::read_obstacles(*obstacles, *model.robot);
  if (const auto plant = root.find("plant")) s.plant = detail::read_plant(*plant, folder, s.urdf_path, s.problem.dof());
  if (const auto methods = root.find("methods"))
    s.methods = detail::read_methods(*methods, s.problem.task_rows(), *s.problem.robot);

  validate_problem(s, root, marks);
  check_method_support(s, root);
  warn_allocating_programs(s);
  return s;
}

}  // namespace holotrack::io
