// `holotrack view SCENARIO.yaml [--q q1,...,qn] [--set key=value]... [--out DIR]`: the report's 3D view of a
// scenario without running it (the start pose, constraints, remote centre, obstacles, body capsules and the
// desired path), to check a new scenario before simulating: DIR/view_frames.json and DIR/view.html.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_error.hpp"
#include "commands.hpp"
#include "frames_file.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/io/yaml_reader.hpp"
#include "kin_command.hpp"
#include "report_command.hpp"
#include "scene_json.hpp"

namespace holotrack::cli {
namespace {

struct ViewOptions {
  std::string scenario;
  std::vector<std::string> q;
  std::vector<std::string> sets;
  std::string out;
};

// p_d(t) at every period of the task (at most kMaxFrameSamples points, and the end), m in the base frame.
nlohmann::json desired_path(const io::Scenario& s) {
  const double period_s = s.problem.period_s;
  const int steps = static_cast<int>(std::floor(s.duration_s / period_s + 1e-9));
  const int stride = std::max(1, (steps + 1 + kMaxFrameSamples - 1) / kMaxFrameSamples);
  nlohmann::json t = nlohmann::json::array(), p = nlohmann::json::array();
  auto add = [&](int k) {
    const Eigen::Vector3d x = s.problem.trajectory->position_m(k * period_s);
    t.push_back(k * period_s);
    p.push_back({std::round(x[0] * 1e5) / 1e5, std::round(x[1] * 1e5) / 1e5, std::round(x[2] * 1e5) / 1e5});
  };
  for (int k = 0; k <= steps; k += stride) add(k);
  if (steps % stride != 0) add(steps);
  return {{"t_s", t}, {"pd_m", p}};
}

void run_view(const ViewOptions& options) {
  std::vector<std::pair<std::string, std::string>> overrides;
  for (const auto& text : options.sets) overrides.push_back(io::parse_override(text));
  const io::Scenario s = io::load_scenario(options.scenario, overrides);
  for (const auto& w : s.warnings) warn(s.source + ": " + w);
  const model::Robot& robot = *s.problem.robot;
  const Eigen::VectorXd q = options.q.empty() ? s.start_q : parse_joint_values(options.q, robot);
  for (int i = 0; i < robot.dof(); ++i)
    if (q[i] < robot.limits().position_lower[i] || q[i] > robot.limits().position_upper[i])
      warn("--q: joint " + std::to_string(i + 1) + " '" + robot.joint(i).name + "' is outside its limits");
  SceneSampler sampler(s.problem);
  sampler.add(0.0, -1, q, sampler.tip_at(q));
  nlohmann::json doc = sampler.document(options.q.empty() ? "start pose" : "--q pose", 1);
  doc["desired"] = desired_path(s);
  doc["scenario"] = {{"name", s.name}, {"source", s.source}, {"duration_s", s.duration_s}};
  const std::filesystem::path dir =
      options.out.empty() ? std::filesystem::path("out") / s.name : std::filesystem::path(options.out);
  io::write_file_atomically((dir / "view_frames.json").string(), doc.dump() + "\n");
  const ReportResult r = write_view_page(dir.string());
  if (!r.written) throw Error({"", 0, ""}, "no view.html written: " + r.problem);
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* view = app.add_subcommand(
      "view", "The 3D view of a scenario without running it (start pose, constraints, obstacles, desired path)");
  view->add_option("scenario", options->scenario, "scenario file (docs/scenario.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  view->add_option("--q", options->q,
                   "the pose to draw, q1,...,qn in rad (m prismatic), numbers or expressions such as -pi/6; "
                   "default: the scenario's start. Write --q=-0.5,... when the first value is negative")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->type_name("Q1,...,QN");
  view->add_option("--set", options->sets, "override a scenario key before loading")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  view->add_option("--out", options->out, "output directory (default out/<scenario name>)")->type_name("DIR");
  view->callback([options] { run_view(*options); });
}

}  // namespace holotrack::cli
