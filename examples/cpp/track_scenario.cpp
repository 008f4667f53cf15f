// Your own control loop around holotrack's controllers: load a scenario, build each method's controller, and step
// it against a plant of your own (here theta += T u, a perfect velocity-controlled arm), then print what happened.
//   track_scenario SCENARIO.yaml [METHOD_LABEL...]
// One line per method: its label, steps run, how many of each step status, the largest tip error (m) and the
// largest command (rad/s).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "holotrack/control/method.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/version.hpp"

namespace {

struct LoopResult {
  int steps = 0;
  std::array<int, holotrack::control::step_status_count> status_counts{};
  double max_abs_error_m = 0.0;  // max over samples and axes of |p_d(t_k) - p(theta_k)|
  double max_abs_command_radps = 0.0;
};

LoopResult run_loop(const holotrack::io::Scenario& scenario, const holotrack::control::MethodSpec& method) {
  using namespace holotrack;
  const task::TrackingProblem problem = scenario.problem_for(method);
  const auto controller = control::make_controller(problem, method);  // allocates here, never in step()
  const int n = problem.dof();
  const double period_s = problem.period_s;
  const int steps = static_cast<int>(std::lround(scenario.duration_s / period_s));

  kinematics::Workspace kin(*problem.robot);
  Eigen::VectorXd theta_rad = scenario.start_q;
  Eigen::VectorXd u_prev_radps = Eigen::VectorXd::Zero(n);
  control::Command command(n);
  Eigen::Vector3d desired_m, desired_velocity_mps;
  LoopResult result;
  for (int k = 0; k <= steps; ++k) {  // samples t_k = k T, k = 0..steps, as holotrack run logs them
    const double t_s = k * period_s;
    kinematics::compute_forward(*problem.robot, theta_rad, kin);
    problem.trajectory->evaluate(t_s, desired_m, desired_velocity_mps);
    const Eigen::Vector3d error_m = desired_m - kinematics::point_position_m(kin, problem.tip);
    result.max_abs_error_m = std::max(result.max_abs_error_m, error_m.cwiseAbs().maxCoeff());

    controller->step(theta_rad, t_s, u_prev_radps, command);  // never throws; the status says how it went
    ++result.steps;
    ++result.status_counts[static_cast<int>(command.info.status)];
    result.max_abs_command_radps = std::max(result.max_abs_command_radps, command.u.cwiseAbs().maxCoeff());
    theta_rad += period_s * command.u;  // the plant: your arm's driver goes here
    u_prev_radps = command.u;
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace holotrack;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [METHOD_LABEL...]\n", argv[0]);
    return 2;
  }
  try {
    const io::Scenario scenario = io::load_scenario(argv[1]);
    const std::vector<std::string> wanted(argv + 2, argv + argc);
    std::printf("holotrack %s, %s: %d joints\n", holotrack::version(), scenario.name.c_str(), scenario.problem.dof());
    for (const control::MethodSpec& method : scenario.methods) {
      if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), method.label) == wanted.end()) continue;
      const LoopResult r = run_loop(scenario, method);
      std::printf("%s steps=%d", method.label.c_str(), r.steps);
      for (int s = 0; s < control::step_status_count; ++s)
        std::printf(" %s=%d", control::to_string(static_cast<control::StepStatus>(s)), r.status_counts[s]);
      std::printf(" max_abs_error_m=%.12e max_abs_command_radps=%.12e\n", r.max_abs_error_m, r.max_abs_command_radps);
    }
  } catch (const holotrack::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
