// Eq 3.83-3.85 (the one-stage program) with each feature of the examples: every N = 1 SQP block without obstacles
// (full pose, the remote centre, the constraint feedback on a rheonomic or noisy task, two constraints on two links,
// every smooth objective term, the thesis' blocks), run on the ideal plant for 3 s; at its solved steps the returned
// command meets the KKT conditions, solved for by least squares without the solver's multipliers
// (support/kkt_check.hpp), on the program whose derivatives tests/control/horizon_test.cpp checks against central
// differences. (Obstacles add inequalities: tests/control/horizon_test.cpp and tests/solvers/sqp_inequality_test.cpp
// check those.)
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "holotrack/io/scenario.hpp"
#include "support/kkt_check.hpp"

namespace holotrack {
namespace {

TEST(SqpKkt, EveryOneStageBlockOfTheExamplesMeetsKktAtItsSolvedSteps) {
  std::vector<std::string> files;
  for (const char* dir : {"/examples", "/examples/thesis"})
    for (const auto& entry : std::filesystem::directory_iterator(std::string(HOLOTRACK_SOURCE_DIR) + dir))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  int blocks = 0, checked = 0;
  for (const std::string& file : files) {
    const io::Scenario scenario = io::load_scenario(file);
    for (const auto& method : scenario.methods) {
      if (method.kind != control::MethodKind::Sqp || method.sqp.horizon != 1) continue;
      const task::TrackingProblem problem = scenario.problem_for(method);
      if (problem.obstacles.pairs() > 0) continue;
      // w_em (eq 2.66) penalises each joint on the side of its nearer limit: its gradient jumps at mid-range, and a
      // step that stops on the kink has no stationary point to meet (measured: 4e-4 there, 1e-10 elsewhere).
      if (method.sqp.objective.extended_manipulability > 0.0) continue;
      SCOPED_TRACE(file + ": " + method.label);
      ++blocks;
      control::SqpSettings s = method.sqp;
      s.backend = control::SqpBackend::Own;
      s.tolerance = 1e-10;  // what expect_kkt's bounds assume
      control::SqpController sqp(problem, s);
      Eigen::VectorXd theta = scenario.start_q, u = Eigen::VectorXd::Zero(problem.dof());
      control::Command cmd(problem.dof());
      const int steps = static_cast<int>(3.0 / problem.period_s);
      for (int k = 0; k < steps; ++k) {
        sqp.step(theta, k * problem.period_s, u, cmd);
        if (cmd.info.status == control::StepStatus::Solved && !cmd.info.guard_clipped && k % 4 == 0) {
          SCOPED_TRACE(k);
          const test::Kkt kkt = test::kkt_at(sqp, cmd.u);
          EXPECT_LT(kkt.violation, 1e-9);  // the tolerance 1e-10 on every equality, with room for the guard's rounding
          // The solver stops once its QP step is below 1e3 tolerance (1e-7): the Lagrangian's gradient is then left
          // at about |B d| <= 1e-6 for |B| <= 10. Absolute, since some objectives' gradients are ~1e-12 at their
          // optimum (alpha = 0's w_b), where a relative residual says nothing. Measured: at most 2e-7.
          EXPECT_LT(kkt.stationarity_abs, 1e-6);
          EXPECT_GE(kkt.sign, -1e-6);  // bound multipliers of the right sign
          ++checked;
        }
        u = cmd.u;
        theta += u * problem.period_s;
      }
    }
  }
  EXPECT_GE(blocks, 15);
  EXPECT_GE(checked, 10 * blocks);
}

}  // namespace
}  // namespace holotrack
