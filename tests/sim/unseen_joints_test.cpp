// No motion on directions the SQP's program does not see: for every SQP block of every example scenario, a joint
// that no row, no inequality and no objective term sees keeps its command from one step to the next, with every
// backend (own, nlopt_slsqp, pyopt_slsqp). The tie-break is the warm start: each step starts from u_prev (or the
// shifted plan), and along such a joint the program's gradient and the solver's starting Hessian mu I give no step, so
// the objective is not changed at all (no term is added), and the optimum among the tied commands is the nearest.
// Which joints those are is found independently of the solver, by finite differences of the block's own program
// (HorizonProblem at N = 1, the stage every horizon repeats): f, c and h unchanged to 1e-13 when u_j alone moves by
// +-0.2 rad/s, at 12 random states. Then a closed loop of the block (its scenario's plant, 4 s) must not move such a
// joint's command by more than 1e-6 rad/s between two steps (the default run's wrist joint swung +-4 rad/s before).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

std::vector<std::string> example_files() {
  std::vector<std::string> files;
  for (const char* dir : {"/examples", "/examples/thesis"})
    for (const auto& entry : std::filesystem::directory_iterator(std::string(HOLOTRACK_SOURCE_DIR) + dir))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// The joints whose command changes neither f nor c nor h of the program at any of the sampled states.
std::vector<int> unseen_joints(const task::TrackingProblem& problem, control::SqpSettings settings, std::mt19937& rng) {
  settings.horizon = 1;
  control::HorizonProblem nlp(problem, settings);
  const int n = problem.dof(), m = nlp.equalities(), p = nlp.inequalities();
  const auto& limits = problem.robot->limits();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  Eigen::VectorXd lower(n), upper(n), g(n), c(m), c1(m), h(p), h1(p), theta(n), u_prev(n), u(n);
  Eigen::MatrixXd J(m, n), H(p, n);
  for (int sample = 0; sample < 12; ++sample) {
    for (int i = 0; i < n; ++i) {
      theta[i] =
          limits.position_lower[i] + (0.1 + 0.8 * unit(rng)) * (limits.position_upper[i] - limits.position_lower[i]);
      u_prev[i] = 0.3 * limits.velocity_max[i] * (2.0 * unit(rng) - 1.0);
      u[i] = u_prev[i] + 0.1 * (2.0 * unit(rng) - 1.0);
    }
    nlp.set_step(theta, 0.37 * sample, u_prev, lower, upper);
    const double f = nlp.evaluate_all(u, g, c, J, h, H);
    for (int j = 0; j < n; ++j)
      for (const double delta : {-0.2, 0.2}) {
        Eigen::VectorXd v = u;
        v[j] += delta;
        const double f1 = nlp.evaluate_all(v, g, c1, J, h1, H);
        // Roundoff of f (|f| < 10), of positions in m and of FCL's distances is below 1e-14; a seen joint moves them
        // by T delta |d/dtheta| ~ 1e-2 |d/dtheta|, far above 1e-13 wherever the derivative is not exactly zero.
        const bool moved = std::abs(f1 - f) > 1e-13 || (m > 0 && (c1 - c).lpNorm<Eigen::Infinity>() > 1e-13) ||
                           (p > 0 && (h1 - h).lpNorm<Eigen::Infinity>() > 1e-13);
        if (moved) seen[static_cast<std::size_t>(j)] = true;
      }
  }
  std::vector<int> out;
  for (int j = 0; j < n; ++j)
    if (!seen[static_cast<std::size_t>(j)]) out.push_back(j);
  return out;
}

TEST(UnseenJoints, NoSqpBlockOfTheExamplesMovesAJointItsProgramDoesNotSee) {
  std::mt19937 rng(2027);
  int blocks = 0, unseen_pairs = 0;
  for (const std::string& file : example_files()) {
    io::Scenario scenario = io::load_scenario(file);
    scenario.duration_s = std::min(scenario.duration_s, 4.0);
    for (const auto& method : scenario.methods) {
      if (method.kind != control::MethodKind::Sqp) continue;
      SCOPED_TRACE(file + ": " + method.label);
      ++blocks;
      const std::vector<int> unseen = unseen_joints(scenario.problem_for(method), method.sqp, rng);
      if (unseen.empty()) continue;
      // Every backend on the same block: the own SQP, NLopt's SLSQP to the block's tolerance, and stopped as pyOpt's.
      for (const auto& [backend, name] :
           {std::pair{control::SqpBackend::Own, "own"}, std::pair{control::SqpBackend::NloptSlsqp, "nlopt_slsqp"},
            std::pair{control::SqpBackend::PyoptSlsqp, "pyopt_slsqp"}}) {
        control::MethodSpec run = method;
        run.sqp.backend = backend;
        const sim::Log log = sim::run(scenario, run, sim::default_controller_factory());
        for (const int j : unseen) {
          ++unseen_pairs;
          double worst = 0.0;
          for (int k = 1; k < log.rows(); ++k)
            worst = std::max(worst, std::abs(log.u_radps(j, k) - log.u_radps(j, k - 1)));
          std::printf("[ measured ] %s %s (%s): joint %d unseen, max |u(k) - u(k-1)| %.2e rad/s\n",
                      std::filesystem::path(file).filename().c_str(), method.label.c_str(), name, j + 1, worst);
          EXPECT_LE(worst, 1e-6) << name << ", joint " << j + 1;
        }
      }
    }
  }
  EXPECT_GE(blocks, 20);
  // The thesis blocks' wrist joint 7 (the tip on its axis, nothing attached beyond it) at least: the test has cases.
  EXPECT_GE(unseen_pairs, 3 * 8);
}

}  // namespace
}  // namespace holotrack
