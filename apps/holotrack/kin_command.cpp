#include "kin_command.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>

#include "cli_error.hpp"
#include "commands.hpp"
#include "holotrack/io/yaml_reader.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/manipulability/gram_volume.hpp"

namespace holotrack::cli {
namespace {

struct KinOptions {
  std::string scenario;
  std::vector<std::string> q;
  std::vector<std::string> sets;
  bool json = false;
};

nlohmann::json to_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

std::string fixed(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.00000" for rounding noise
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

void print_table(const io::Scenario& s, const nlohmann::json& r) {
  const auto& robot = *s.problem.robot;
  std::cout << "scenario  " << s.name << " (" << s.source << ")\n"
            << "chain     " << robot.base_link() << " -> " << r["tip_link"].get<std::string>() << ", " << robot.dof()
            << " joints\n\n"
            << "joint  name                      q_rad     q_deg\n";
  for (int i = 0; i < robot.dof(); ++i) {
    const double q = r["q_rad"][static_cast<std::size_t>(i)].get<double>();
    char line[160];
    std::snprintf(line, sizeof line, "%5d  %-22s %9.5f %9.3f\n", i + 1, robot.joint(i).name.c_str(), q,
                  q * 180.0 / std::numbers::pi);
    std::cout << line;
  }
  const auto& p = r["tip_position_m"];
  const auto& rpy = r["tip_rpy_rad"];
  std::cout << "\ntip position     " << fixed(1e3 * p[0].get<double>(), 2) << "  " << fixed(1e3 * p[1].get<double>(), 2)
            << "  " << fixed(1e3 * p[2].get<double>(), 2) << " mm (base frame)\n"
            << "tip rpy          " << fixed(rpy[0].get<double>(), 5) << "  " << fixed(rpy[1].get<double>(), 5) << "  "
            << fixed(rpy[2].get<double>(), 5) << " rad (R = Rz Ry Rx)\n"
            << "w (position)     " << r["w"].get<double>() << "\n";
  if (r["constraint"].is_null()) {
    std::cout << "constraint       none\n";
  } else {
    const auto& c = r["constraint_point_m"];
    std::cout << "constraint       " << r["constraint"].get<std::string>() << " at "
              << fixed(1e3 * c[0].get<double>(), 2) << "  " << fixed(1e3 * c[1].get<double>(), 2) << "  "
              << fixed(1e3 * c[2].get<double>(), 2) << " mm\n"
              << "w_b              " << r["w_b"].get<double>() << "\n"
              << "w_r              " << r["w_r"].get<double>() << "\n";
  }
  std::cout << "\nJacobian of the tip (base frame; rows vx vy vz in m/rad, wx wy wz in rad/rad):\n";
  for (const auto& row : r["jacobian"]) {
    for (const auto& v : row) {
      const std::string text = fixed(v.get<double>(), 5);
      std::cout << (text.front() == '-' ? " " : "  ") << text;
    }
    std::cout << "\n";
  }
}

void run_kin(const KinOptions& options) {
  std::vector<std::pair<std::string, std::string>> overrides;
  for (const auto& text : options.sets) overrides.push_back(io::parse_override(text));
  const io::Scenario s = io::load_scenario(options.scenario, overrides);
  for (const auto& w : s.warnings) warn(s.source + ": " + w);
  const auto& robot = *s.problem.robot;
  const Eigen::VectorXd q = options.q.empty() ? s.start_q : parse_joint_values(options.q, robot);
  for (int i = 0; i < robot.dof(); ++i)
    if (q[i] < robot.limits().position_lower[i] || q[i] > robot.limits().position_upper[i])
      warn("--q: joint " + std::to_string(i + 1) + " '" + robot.joint(i).name + "' is outside its limits");
  const nlohmann::json report = kinematics_report(s, q);
  if (options.json)
    std::cout << report.dump(2) << "\n";
  else
    print_table(s, report);
}

}  // namespace

Eigen::VectorXd parse_joint_values(const std::vector<std::string>& texts, const model::Robot& robot) {
  if (static_cast<int>(texts.size()) != robot.dof())
    throw Error({"", 0, "--q"}, "expected " + std::to_string(robot.dof()) + " joint values q1,...,qn, got " +
                                    std::to_string(texts.size()));
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const auto value = io::parse_expression(texts[static_cast<std::size_t>(i)]);
    if (!value || !std::isfinite(*value))
      throw Error({"", 0, "--q"}, "expected a finite number (or an expression such as pi/6) for joint " +
                                      std::to_string(i + 1) + ", got '" + texts[static_cast<std::size_t>(i)] + "'");
    q[i] = *value;
  }
  return q;
}

nlohmann::json kinematics_report(const io::Scenario& s, const Eigen::VectorXd& q) {
  const auto& robot = *s.problem.robot;
  const int n = robot.dof();
  kinematics::Workspace ws(robot);
  kinematics::compute_forward(robot, q, ws);
  kinematics::Matrix6X J(6, n);
  kinematics::point_jacobian(robot, ws, s.problem.tip, J);  // eq 2.24
  manipulability::GramVolume position_volume(3, n);
  const double w = position_volume.compute(J.topRows<3>(), false);  // eq 2.49 on S J, S of eq 4.1

  nlohmann::json r;
  r["scenario"] = s.name;
  r["joint_names"] = nlohmann::json::array();
  for (const auto& j : robot.joints()) r["joint_names"].push_back(j.name);
  r["q_rad"] = to_json(q);
  r["tip_link"] = robot.tip_link();
  r["tip_position_m"] = to_json(kinematics::point_position_m(ws, s.problem.tip));
  r["tip_rpy_rad"] =
      to_json(kinematics::rpy_from_rotation(kinematics::point_rotation(ws, s.problem.tip)));  // eqs 2.15-2.17
  r["jacobian"] = nlohmann::json::array();
  for (int row = 0; row < 6; ++row) r["jacobian"].push_back(to_json(J.row(row).transpose()));
  r["w"] = w;
  r["position_only"] = s.problem.position_only;
  if (s.problem.constraints.empty()) {
    r["constraint"] = nullptr;
    r["constraint_point_m"] = nullptr;
    r["w_b"] = nullptr;
    r["w_r"] = nullptr;
  } else {
    const auto& c = s.problem.constraints.front();
    manipulability::ConstrainedJacobian constrained(robot, s.problem.tip, c, s.problem.position_only);
    constrained.compute(ws, false);
    r["constraint"] = c.name;
    r["constraint_point_m"] = to_json(kinematics::point_position_m(ws, c.point));
    r["w_b"] = constrained.w_b();  // eq 2.68
    r["w_r"] = constrained.w_r();  // eq 2.69
  }
  return r;
}

void add_kin_command(CLI::App& app) {
  auto options = std::make_shared<KinOptions>();
  CLI::App* kin =
      app.add_subcommand("kin", "Kinematics of one configuration: tip pose, Jacobian, manipulability indexes");
  kin->add_option("scenario", options->scenario, "scenario file (docs/scenario.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  kin->add_option("--q", options->q,
                  "joint values q1,...,qn in rad (m for prismatic joints); numbers or expressions such as -pi/6; "
                  "default: the scenario's start. Write --q=-0.5,... when the first value is negative")
      ->delimiter(',')
      ->allow_extra_args(false)  // one comma-separated word, so that a positional may follow
      ->type_name("Q1,...,QN");
  kin->add_option("--set", options->sets,
                  "override a scenario key before loading, e.g. --set model.tool_offset_m=[0,0,0.1]")
      ->allow_extra_args(false)  // one override per --set; repeat --set for more
      ->type_name("KEY=VALUE");
  kin->add_flag("--json", options->json, "print one JSON object instead of the table");
  kin->callback([options] { run_kin(*options); });
}

}  // namespace holotrack::cli
