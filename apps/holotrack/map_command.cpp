// `holotrack map SCENARIO.yaml --x J[:LO:HI] --y J[:LO:HI] [--steps N] [--q q1,...,qn] [--set key=value]...
//  [--out DIR] [--no-report]`: the manipulability maps of thesis 4.3 (Figures 4.10, 4.11, 4.13): w of the tip
// (eq 2.49 on the task's position rows) and, with a constraint, w_b and w_r of the first one (eqs 2.68-2.69) over an
// N x N grid of two joints, the others at the scenario's start (or --q). Writes DIR/map.csv (docs/outputs.md), then
// draws DIR/report.html and DIR/figures/map_*.png as `holotrack report DIR` does.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli_error.hpp"
#include "commands.hpp"
#include "kin_command.hpp"
#include "report_command.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/io/yaml_reader.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/manipulability/gram_volume.hpp"

namespace holotrack::cli {
namespace {

struct MapOptions {
  std::string scenario, x, y, out;
  int steps = 121;
  std::vector<std::string> q, sets;
  bool no_report = false;
};

struct Axis {
  int joint = 0;  // 0-based
  double lo = 0.0, hi = 0.0;
};

// "J" (1-based joint, its position limits) or "J:LO:HI" (radians; numbers or expressions such as -pi/2).
Axis parse_axis(const std::string& text, const model::Robot& robot, const std::string& option) {
  const auto bad = [&](const std::string& what) {
    return Error({"", 0, option}, "expected J or J:LO:HI (a joint 1.." + std::to_string(robot.dof()) +
                                      " and its range in rad, LO < HI), got '" + text + "'" + what);
  };
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t colon; (colon = text.find(':', start)) != std::string::npos; start = colon + 1)
    parts.push_back(text.substr(start, colon - start));
  parts.push_back(text.substr(start));
  if (parts.size() != 1 && parts.size() != 3) throw bad("");
  const auto joint = io::parse_expression(parts[0]);
  if (!joint || *joint != std::floor(*joint) || *joint < 1 || *joint > robot.dof()) throw bad(": no such joint");
  Axis a;
  a.joint = static_cast<int>(*joint) - 1;
  a.lo = robot.limits().position_lower[a.joint];
  a.hi = robot.limits().position_upper[a.joint];
  if (parts.size() == 3) {
    const auto lo = io::parse_expression(parts[1]), hi = io::parse_expression(parts[2]);
    if (!lo || !hi || !std::isfinite(*lo) || !std::isfinite(*hi) || !(*lo < *hi)) throw bad(": not a range LO < HI");
    a.lo = *lo;
    a.hi = *hi;
  }
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi)) throw bad(": the joint has no finite limits, give LO:HI");
  return a;
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

void run_map(const MapOptions& o) {
  std::vector<std::pair<std::string, std::string>> overrides;
  for (const auto& text : o.sets) overrides.push_back(io::parse_override(text));
  const io::Scenario s = io::load_scenario(o.scenario, overrides);
  for (const auto& w : s.warnings) warn(s.source + ": " + w);
  const auto& robot = *s.problem.robot;
  const Axis x = parse_axis(o.x, robot, "--x"), y = parse_axis(o.y, robot, "--y");
  if (x.joint == y.joint)
    throw Error({"", 0, "--y"}, "expected a joint other than --x's, got joint " + std::to_string(y.joint + 1));
  Eigen::VectorXd q = o.q.empty() ? s.start_q : parse_joint_values(o.q, robot);
  const int n = robot.dof(), N = o.steps;
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X J(6, n);
  manipulability::GramVolume tip_volume(3, n);
  std::unique_ptr<manipulability::ConstrainedJacobian> constrained;
  if (!s.problem.constraints.empty())
    constrained = std::make_unique<manipulability::ConstrainedJacobian>(
        robot, s.problem.tip, s.problem.constraints.front(), s.problem.position_only);
  const std::string xs = "theta_" + std::to_string(x.joint + 1) + "_rad",
                    ys = "theta_" + std::to_string(y.joint + 1) + "_rad";
  std::string text = xs + "," + ys + ",w" + (constrained ? ",w_b,w_r" : "") + "\n";
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      q[x.joint] = x.lo + (x.hi - x.lo) * i / (N - 1);
      q[y.joint] = y.lo + (y.hi - y.lo) * j / (N - 1);
      kinematics::compute_forward(robot, q, ws);
      kinematics::point_jacobian(robot, ws, s.problem.tip, J);
      text += number(q[x.joint]) + "," + number(q[y.joint]) + "," + number(tip_volume.compute(J.topRows<3>(), false));
      if (constrained) {
        constrained->compute(ws, false);
        text += "," + number(constrained->w_b()) + "," + number(constrained->w_r());  // eqs 2.68-2.69
      }
      text += "\n";
    }
  const std::filesystem::path dir =
      o.out.empty() ? std::filesystem::path("out") / (s.name + "_map") : std::filesystem::path(o.out);
  io::write_file_atomically((dir / "map.csv").string(), text);
  std::printf("map of %s over joints %d (%g to %g rad) and %d (%g to %g rad), %d x %d points\nwrote %s\n",
              s.name.c_str(), x.joint + 1, x.lo, x.hi, y.joint + 1, y.lo, y.hi, N, N,
              (dir / "map.csv").string().c_str());
  if (!o.no_report) report_after_command(dir.string());
}

}  // namespace

void add_map_command(CLI::App& app) {
  auto o = std::make_shared<MapOptions>();
  CLI::App* map = app.add_subcommand(
      "map", "Manipulability maps (thesis 4.3): w, w_b and w_r over a grid of two joints, map.csv and figures");
  map->add_option("scenario", o->scenario, "scenario file (docs/scenario.md)")->required()->type_name("SCENARIO.yaml");
  map->add_option("--x", o->x, "the first joint, 1-based, and its range: J (its limits) or J:LO:HI in rad")
      ->required()
      ->type_name("J[:LO:HI]");
  map->add_option("--y", o->y, "the second joint, the same way")->required()->type_name("J[:LO:HI]");
  map->add_option("--steps", o->steps, "grid points per joint (default 121)")
      ->check(CLI::Range(2, 2001))
      ->type_name("N");
  map->add_option("--q", o->q, "the other joints (default: the scenario's start), q1,...,qn in rad")
      ->delimiter(',')
      ->type_name("Q");
  map->add_option("--set", o->sets, "override a scenario key before loading")->type_name("KEY=VALUE");
  map->add_option("--out", o->out, "output directory (default out/<scenario name>_map)")->type_name("DIR");
  map->add_flag("--no-report", o->no_report, "do not draw DIR/figures/ and DIR/report.html");
  map->callback([o] { run_map(*o); });
}

}  // namespace holotrack::cli
