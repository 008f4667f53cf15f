// The SQP's watchdog statuses (docs/reliability.md): an iteration cap or a wall-clock budget that the solver hits
// is reported as MaxIterations / TimeLimit with the best iterate, and the command still lies in the
// velocity limits and the one-period joint-limit box; on both backends.
#include <gtest/gtest.h>

#include "holotrack/control/method.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

bool inside(const task::TrackingProblem& p, const Eigen::VectorXd& q, const Eigen::VectorXd& u) {
  const auto& l = p.robot->limits();
  for (int i = 0; i < p.dof(); ++i) {
    if (!(std::abs(u[i]) <= l.velocity_max[i])) return false;
    const double next = q[i] + p.period_s * u[i];
    if (next > l.position_upper[i] + 1e-12 || next < l.position_lower[i] - 1e-12) return false;
  }
  return true;
}

// Counts of each status over 40 closed-loop steps of thesis 4.5 with the given SQP settings.
std::array<int, control::step_status_count> statuses(const control::SqpSettings& settings) {
  const auto p = test::thesis_4_5_problem();
  control::MethodSpec m;
  m.kind = control::MethodKind::Sqp;
  m.sqp = settings;
  auto controller = control::make_controller(p, m);
  control::Command cmd(p.dof());
  Eigen::VectorXd q = test::table_4_2_start();
  std::array<int, control::step_status_count> counts{};
  for (int k = 0; k < 40; ++k) {
    controller->step(q, k * p.period_s, cmd.u, cmd);
    EXPECT_TRUE(cmd.u.allFinite());
    EXPECT_TRUE(inside(p, q, cmd.u)) << "step " << k;
    ++counts[static_cast<std::size_t>(cmd.info.status)];
    q += p.period_s * cmd.u;
  }
  return counts;
}

TEST(Watchdog, IterationCapAndTimeBudgetAreReportedWithABoundedCommand) {
  for (const auto backend : {control::SqpBackend::Own, control::SqpBackend::NloptSlsqp}) {
    control::SqpSettings capped;
    capped.backend = backend;
    capped.max_iterations = 1;
    const auto c = statuses(capped);
    EXPECT_GT(c[static_cast<std::size_t>(control::StepStatus::MaxIterations)], 0) << static_cast<int>(backend);
    EXPECT_EQ(c[static_cast<std::size_t>(control::StepStatus::Fallback)], 0);
    control::SqpSettings timed;
    timed.backend = backend;
    timed.time_budget_us = 1e-3;  // far below one iteration
    const auto t = statuses(timed);
    EXPECT_GT(t[static_cast<std::size_t>(control::StepStatus::TimeLimit)], 0) << static_cast<int>(backend);
  }
}

}  // namespace
}  // namespace holotrack
