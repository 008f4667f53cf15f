// The SQP's two practitioner settings, checked against the plant they model by forward kinematics alone:
// latency_s (plan from theta + L u_prev at t + L) and tracking_gain_per_s (stage k asks the measured error times
// r^(k+1), r = 1 - k_e T). Both are off in the thesis' law.
#include <gtest/gtest.h>

#include <random>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

control::SqpSettings tight_settings(int horizon = 1) {
  control::SqpSettings s;
  s.alpha = 0.9;
  s.epsilon_radps = 0.5;
  s.tolerance = 1e-10;
  s.horizon = horizon;
  return s;
}

Eigen::Vector3d tip_m(const task::TrackingProblem& p, const Eigen::VectorXd& theta) {
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, theta, ws);
  return kinematics::point_position_m(ws, p.tip);
}

Eigen::Vector3d desired_m(const task::TrackingProblem& p, double t_s) {
  Eigen::Vector3d position, velocity;
  p.trajectory->evaluate(t_s, position, velocity);
  return position;
}

// The ideal plant with a pure delay L < T: the command computed from theta_k acts on [t_k + L, t_k + T + L], so the
// angles when it ends are theta_k + L u_(k-1) + T u_k. Returns the largest tip error at those instants over steps
// 40..79 (after the start-up, whose first seconds the trust box may make infeasible), where the equality asks p_d(t_k +
// L + T).
double worst_error_at_command_ends_m(double plant_latency_s, double method_latency_s, int horizon) {
  const auto p = test::thesis_4_5_problem();
  auto s = tight_settings(horizon);
  s.latency_s = method_latency_s;
  control::SqpController sqp(p, s);
  const double T = p.period_s, L = plant_latency_s;
  Eigen::VectorXd theta = test::table_4_2_start(), u_prev = Eigen::VectorXd::Zero(7);
  control::Command cmd(7);
  double worst = 0.0;
  for (int k = 0; k < 80; ++k) {
    sqp.step(theta, k * T, u_prev, cmd);
    if (k >= 40) {
      EXPECT_EQ(cmd.info.status, control::StepStatus::Solved) << "step " << k;
      const Eigen::VectorXd end = theta + L * u_prev + T * cmd.u;
      worst = std::max(worst, (desired_m(p, k * T + L + T) - tip_m(p, end)).norm());
    }
    theta += L * u_prev + (T - L) * cmd.u;
    u_prev = cmd.u;
  }
  return worst;
}

// With latency_s equal to the plant's delay, the tip is where eq 3.84a asks it, one period after the command starts to
// act, to the solve tolerance (1e-10 on the equality; 1e-8 m leaves room for roundoff). The same
// plant with latency_s = 0 misses by the change of u over L (~1e-5 m here): the check can fail.
TEST(SqpPrediction, LatencyCompensationPutsTheTipOnThePathOfTheDelayedPlant) {
  for (const int horizon : {1, 5}) {
    SCOPED_TRACE(horizon);
    EXPECT_LT(worst_error_at_command_ends_m(0.02, 0.02, horizon), 1e-8);
    EXPECT_GT(worst_error_at_command_ends_m(0.02, 0.0, horizon), 1e-6);
  }
}

// From angles 1-2 mm off the path, the first stage asks FK(theta + T u) = p_d(t + T) - r e, e = p_d(t) - FK(theta),
// r = 1 - k_e T; the thesis' law (k_e = 0) asks r = 0. Checked at the returned command by forward kinematics, to the
// equality's tolerance (1e-10) with margin, at N = 1 and N = 4 (the first stage is the same row at every N).
TEST(SqpPrediction, TrackingGainDecaysTheMeasuredErrorByRPerPeriod) {
  const auto p = test::thesis_4_5_problem();
  const double T = p.period_s;
  Eigen::VectorXd theta = test::table_4_2_start();
  theta[1] += 0.002;
  theta[3] -= 0.001;
  const double t = 0.4;
  const Eigen::Vector3d e = desired_m(p, t) - tip_m(p, theta);
  ASSERT_GT(e.norm(), 1e-3);
  for (const int horizon : {1, 4}) {
    for (const double k_e : {0.0, 4.0, 10.0}) {
      SCOPED_TRACE(testing::Message() << "N " << horizon << " k_e " << k_e);
      auto s = tight_settings(horizon);
      s.tracking_gain_per_s = k_e;
      control::SqpController sqp(p, s);
      control::Command cmd(7);
      sqp.step(theta, t, Eigen::VectorXd::Zero(7), cmd);
      ASSERT_EQ(cmd.info.status, control::StepStatus::Solved);
      const double r = 1.0 - k_e * T;
      const Eigen::Vector3d asked = desired_m(p, t + T) - (k_e > 0.0 ? r : 0.0) * e;
      EXPECT_LT((asked - tip_m(p, theta + T * cmd.u)).norm(), 1e-8);
    }
  }
}

}  // namespace
}  // namespace holotrack

namespace holotrack {
namespace {

// With latency_s the program plans from theta + L u_prev, but the command guard clips u into the one-period box at
// the measured theta. Stage 0 keeps to both boxes, so the guard never changes the solver's command: over random
// states with one joint 5-20 mrad inside a limit and u_prev moving it away (the predicted box then allows more
// speed towards the limit than the measured one), the command lies in the measured box (checked by
// control::command_box, not by the guard's flag alone) and guard_clipped stays false. Tolerance 1e-12 rad/s: the
// bounds are met exactly by DenseQp's bound handling, the slack is for the comparison only.
TEST(SqpPrediction, LatencyCompensatedCommandNeedsNoGuard) {
  const auto p = test::thesis_4_5_problem();
  const auto& limits = p.robot->limits();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd lower(7), upper(7);
  int near_limit_steps = 0;
  for (const int horizon : {1, 3}) {
    auto s = tight_settings(horizon);
    s.latency_s = 0.03;
    s.epsilon_radps = 2.0;
    s.tolerance = 1e-8;
    for (int trial = 0; trial < 60; ++trial) {
      control::SqpController sqp(p, s);
      Eigen::VectorXd theta = test::table_4_2_start();
      const int joint = trial % 7;
      const bool at_upper = trial % 2 == 0;
      const double inside = 0.005 + 0.015 * unit(rng);
      theta[joint] = at_upper ? limits.position_upper[joint] - inside : limits.position_lower[joint] + inside;
      Eigen::VectorXd u_prev = Eigen::VectorXd::Zero(7);
      u_prev[joint] = (at_upper ? -1.0 : 1.0) * limits.velocity_max[joint] * (0.3 + 0.5 * unit(rng));
      control::Command cmd(7);
      sqp.step(theta, 0.4 + 0.05 * trial, u_prev, cmd);
      control::command_box(limits, theta, p.period_s, lower, upper);
      SCOPED_TRACE(testing::Message() << "N " << horizon << " trial " << trial);
      EXPECT_FALSE(cmd.info.guard_clipped);
      EXPECT_TRUE((cmd.u.array() >= lower.array() - 1e-12).all() && (cmd.u.array() <= upper.array() + 1e-12).all());
      if (cmd.u[joint] * (at_upper ? 1.0 : -1.0) > 0.0) ++near_limit_steps;  // commanded towards the limit
    }
  }
  EXPECT_GT(near_limit_steps, 0);  // the box's side towards the limit was reached for, so it was tested
}

}  // namespace
}  // namespace holotrack
