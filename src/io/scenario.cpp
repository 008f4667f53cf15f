// load_scenario: the file, its overrides, then each section in order (docs/scenario.md).
#include "holotrack/io/scenario.hpp"

#include <filesystem>

#include "holotrack/control/kinematic_control.hpp"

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

// TrackingProblem::validate names problem fields without lines: put each where the scenario sets it. The period and
// the feedback gain never get here: the task section applies their rules (task::period_problem,
// feedback_gain_problem) at their nodes.
void validate_problem(const Scenario& s, const YamlNode& root) {
  try {
    s.problem.validate(s.source);
  } catch (const Error& e) {
    if (e.where().line > 0) throw;
    const std::string& key = e.where().key;
    const YamlNode task = root.child("task");
    if (key.rfind("constraints", 0) == 0 && task.find("constraints")) task.child("constraints").fail(e.message());
    if (key.rfind("remote_centre", 0) == 0 && task.find("remote_centre")) task.child("remote_centre").fail(e.message());
    if (key.rfind("limits", 0) == 0) {
      const YamlNode model = root.child("model");
      const auto limits = model.find("limits");
      if (limits && limits->find("velocity_max_radps")) limits->child("velocity_max_radps").fail(e.message());
      if (limits && limits->find("velocity_max_degps")) limits->child("velocity_max_degps").fail(e.message());
      model.child("urdf").fail(e.message() + "; give model.limits.velocity_max_radps");
    }
    root.fail(e.message());
  }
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
    try {
      control::KinematicControl::check_supported(s.problem, method.kc);
    } catch (const Error& e) {
      const std::string& key = e.where().key;  // a task key, or the top-level obstacles
      items[i]
          .renamed("methods." + method.label)
          .child("type")
          .fail(e.message() + " (" + (key == "obstacles" ? key : "task." + key) + ")");
    }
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

  detail::ModelSection model = detail::read_model(root.child("model"), folder);
  s.urdf_path = model.urdf_path;
  s.problem.robot = model.robot;
  s.problem.tip = model.tip;
  s.start_q = detail::read_start(root.child("start"), *model.robot);
  detail::read_task(root.child("task"), folder, s);
  if (const auto obstacles = root.find("obstacles"))
    s.problem.obstacles = detail::read_obstacles(*obstacles, *model.robot);
  if (const auto plant = root.find("plant")) s.plant = detail::read_plant(*plant, folder, s.urdf_path, s.problem.dof());
  if (const auto methods = root.find("methods"))
    s.methods = detail::read_methods(*methods, s.problem.task_rows(), *s.problem.robot);

  validate_problem(s, root);
  check_method_support(s, root);
  return s;
}

}  // namespace holotrack::io
