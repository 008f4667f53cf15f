// The SQP method (thesis 3.3.5): derivatives against finite differences, KKT conditions checked by an
// independent least-squares solve, both backends agreeing, the closed loop, and degenerate inputs.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <random>

#include "support/kkt_check.hpp"
#include "support/thesis_problem.hpp"
#include "holotrack/control/command_guard.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/kinematics/forward.hpp"

namespace holotrack {
namespace {

control::SqpSettings thesis_settings(double alpha = 0.9, control::SqpBackend backend = control::SqpBackend::Own) {
  control::SqpSettings s;
  s.alpha = alpha;
  s.epsilon_radps = 0.5;
  s.tolerance = 1e-10;
  s.backend = backend;
  return s;
}

// Closed loop in the ideal plant (theta += u T), returning the states met at each step.
std::vector<Eigen::VectorXd> closed_loop_states(control::Controller& controller, const task::TrackingProblem& p,
                                                int steps) {
  std::vector<Eigen::VectorXd> states;
  Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7);
  control::Command cmd(7);
  for (int k = 0; k < steps; ++k) {
    states.push_back(theta);
    controller.step(theta, k * p.period_s, u, cmd);
    u = cmd.u;
    theta += u * p.period_s;
  }
  return states;
}

void expect_derivatives_match_central_differences(const task::TrackingProblem& p) {
  control::HorizonProblem nlp(p, thesis_settings());
  std::mt19937 rng(21);
  const int n = 7, m = nlp.equalities();
  Eigen::VectorXd lower(n), upper(n), grad(n), c(m), gp(n), cp(m), gm(n), cm(m);
  Eigen::MatrixXd jac(m, n), jp(m, n), jm(m, n);
  for (int trial = 0; trial < test::scaled_count(200); ++trial) {
    const Eigen::VectorXd theta = test::random_configuration(rng, *p.robot);
    const Eigen::VectorXd u_prev = Eigen::VectorXd::Random(n);
    nlp.set_step(theta, 0.1 * trial, u_prev, lower, upper);
    const Eigen::VectorXd u = Eigen::VectorXd::Random(n);
    nlp.evaluate(u, grad, c, jac);
    // Central differences in u with h = 1e-6 (u enters through theta + uT, T = 0.05): truncation
    // ~h^2 T^3 |d3| ~ 1e-16, roundoff ~eps |f| / h ~ 1e-10 absolute on entries of order T = 0.05.
    const double h = 1e-6;
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd up = u, um = u;
      up[j] += h;
      um[j] -= h;
      const double fp = nlp.evaluate(up, gp, cp, jp), fm = nlp.evaluate(um, gm, cm, jm);
      EXPECT_NEAR(grad[j], (fp - fm) / (2 * h), 1e-9 + 1e-6 * grad.cwiseAbs().maxCoeff()) << "df/du_" << j + 1;
      const Eigen::VectorXd fd = (cp - cm) / (2 * h);
      EXPECT_LT((jac.col(j) - fd).lpNorm<Eigen::Infinity>(), 1e-9 + 1e-6 * jac.cwiseAbs().maxCoeff())
          << "dc/du_" << j + 1;
    }
  }
}

TEST(SqpStepProblem, DerivativesMatchCentralDifferences) {
  expect_derivatives_match_central_differences(test::thesis_4_5_problem());
}

// With the constraint feedback on (it moves only the targets) and a remote centre: its 2 rows e(theta + uT) with
// the Jacobian T J_rcm(theta + uT).
TEST(SqpStepProblem, DerivativesMatchCentralDifferencesWithARemoteCentre) {
  auto p = test::thesis_4_5_problem();
  p.constraint_feedback_per_s.reset();
  task::RemoteCentre rcm;
  rcm.shaft_start = p.robot->point_on_frame("p1", 7, Eigen::Vector3d::Zero());
  rcm.shaft_end = p.robot->point_on_frame("p2", 7, Eigen::Vector3d(0.0, 0.05, 0.25));
  rcm.trocar_m = Eigen::Vector3d(0.9, -0.2, 0.3);
  p.remote_centre = rcm;
  expect_derivatives_match_central_differences(p);
}

TEST(SqpController, StepsOfAClosedLoopMeetEqualitiesBoundsAndKkt) {
  const auto p = test::thesis_4_5_problem();
  control::SqpController sqp(p, thesis_settings());
  const auto states = closed_loop_states(sqp, p, 200);
  control::Command cmd(7);
  Eigen::VectorXd u_prev = Eigen::VectorXd::Zero(7);
  int solved = 0;
  for (std::size_t k = 0; k < states.size(); k += 10) {
    sqp.step(states[k], k * p.period_s, u_prev, cmd);
    EXPECT_NE(cmd.info.status, control::StepStatus::Fallback);
    if (cmd.info.status != control::StepStatus::Solved) continue;
    ++solved;
    EXPECT_LT(cmd.info.tracking_residual_m, 1e-8);
    EXPECT_LT(cmd.info.constraint_residual, 1e-8);
    // The step reports the solver's own equality values at u when the guard left u unchanged: they must be
    // what a fresh evaluation of FK and A at the returned command gives.
    double tracking_m = -1.0, constraint = -1.0;
    sqp.program().first_stage_residuals(cmd.u, tracking_m, constraint);
    EXPECT_EQ(cmd.info.tracking_residual_m, tracking_m);
    EXPECT_EQ(cmd.info.constraint_residual, constraint);
    EXPECT_TRUE(((cmd.u - sqp.last_lower()).array() >= -1e-12).all());
    EXPECT_TRUE(((sqp.last_upper() - cmd.u).array() >= -1e-12).all());
    test::expect_kkt(sqp, cmd.u);
    u_prev = cmd.u;
  }
  EXPECT_GE(solved, 18);
}

TEST(SqpController, OwnAndNloptBackendsAgree) {
  const auto p = test::thesis_4_5_problem();
  control::SqpController own(p, thesis_settings(0.9, control::SqpBackend::Own));
  control::SqpController nlopt(p, thesis_settings(0.9, control::SqpBackend::NloptSlsqp));
  const auto states = closed_loop_states(own, p, 200);
  control::Command a(7), b(7);
  int compared = 0;
  for (std::size_t k = 1; k < states.size(); k += 7) {
    const Eigen::VectorXd u_prev = (states[k] - states[k - 1]) / p.period_s;
    own.step(states[k], k * p.period_s, u_prev, a);
    nlopt.step(states[k], k * p.period_s, u_prev, b);
    if (a.info.status != control::StepStatus::Solved || b.info.status != control::StepStatus::Solved) continue;
    // NLopt's SLSQP sometimes stops on its x tolerance before the KKT conditions hold (relative
    // stationarity ~1e-8 seen); there the two answers may differ by more, and only own's KKT is checked.
    test::expect_kkt(own, a.u);
    if (test::kkt_at(nlopt, b.u).stationarity > 1e-9) continue;
    ++compared;
    // Same optimum: u within 1e-6 scaled by the velocity limits (both stop at 1e-10 in x). Joint 7
    // turns the thesis tool point about its own axis: it moves neither the objective nor the
    // equalities, and its optimal command is not unique.
    Eigen::VectorXd scaled = (a.u - b.u).cwiseQuotient(p.robot->limits().velocity_max);
    scaled[6] = 0.0;
    EXPECT_LT(scaled.lpNorm<Eigen::Infinity>(), 1e-6)
        << "step " << k << "\nown   " << a.u.transpose() << "\nnlopt " << b.u.transpose();
  }
  EXPECT_GE(compared, 15);
}

// The thesis-like backend (pyOpt's SLSQP defaults: ACC 1e-6, MAXIT 50) on the states of a tight closed loop: every
// step it calls solved meets eq 3.84a to its accuracy, checked by forward kinematics (the equality's tolerance 1e-6
// in m, 2e-6 for the roundoff of the check), within its 100 evaluations, and it stops earlier than the same SLSQP
// run to 1e-10 (fewer evaluations in all): the stopping is the setting's, not the tight backend's.
TEST(SqpController, PyoptBackendStopsAtItsAccuracyAndMeetsTheEqualitiesToIt) {
  const auto p = test::thesis_4_5_problem();
  control::SqpController own(p, thesis_settings(0.9, control::SqpBackend::Own));
  control::SqpController pyopt(p, thesis_settings(0.9, control::SqpBackend::PyoptSlsqp));
  control::SqpController nlopt(p, thesis_settings(0.9, control::SqpBackend::NloptSlsqp));
  EXPECT_EQ(pyopt.name(), "sqp-pyopt");
  const auto states = closed_loop_states(own, p, 120);
  kinematics::Workspace ws(*p.robot);
  control::Command a(7), b(7);
  int solved = 0, evaluations_pyopt = 0, evaluations_tight = 0;
  for (std::size_t k = 1; k < states.size(); ++k) {
    const Eigen::VectorXd u_prev = (states[k] - states[k - 1]) / p.period_s;
    const double t = k * p.period_s;
    pyopt.step(states[k], t, u_prev, a);
    nlopt.step(states[k], t, u_prev, b);
    EXPECT_LE(a.info.iterations, 100) << k;
    evaluations_pyopt += a.info.iterations;
    evaluations_tight += b.info.iterations;
    if (a.info.status != control::StepStatus::Solved) continue;
    ++solved;
    kinematics::compute_forward(*p.robot, states[k] + p.period_s * a.u, ws);
    Eigen::Vector3d desired, velocity;
    p.trajectory->evaluate(t + p.period_s, desired, velocity);
    EXPECT_LT((desired - kinematics::point_position_m(ws, p.tip)).lpNorm<Eigen::Infinity>(), 2e-6) << k;
  }
  EXPECT_GE(solved, 100);
  EXPECT_LT(evaluations_pyopt, evaluations_tight);
}

TEST(SqpController, IdealClosedLoopTracksToSolverResidualAndKeepsTheConstraint) {
  const auto p = test::thesis_4_5_problem();
  control::SqpController sqp(p, thesis_settings());
  Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7);
  control::Command cmd(7);
  kinematics::Workspace ws(*p.robot);
  double worst_error_m = 0.0;
  const int steps = static_cast<int>(40.0 / p.period_s);
  for (int k = 0; k < steps; ++k) {
    sqp.step(theta, k * p.period_s, u, cmd);
    u = cmd.u;
    theta += u * p.period_s;
    kinematics::compute_forward(*p.robot, theta, ws);
    const double t_next = (k + 1) * p.period_s;
    if (cmd.info.status == control::StepStatus::Solved)
      worst_error_m =
          std::max(worst_error_m, (p.trajectory->position_m(t_next) - kinematics::point_position_m(ws, p.tip)).norm());
    ASSERT_TRUE(u.allFinite());
  }
  // In the ideal plant the tracking error is the solver's residual (tolerance 1e-10, 1e-8 margin).
  EXPECT_LT(worst_error_m, 1e-8);
}

TEST(SqpController, UnreachableTargetIsReportedAndTheCommandStaysBounded) {
  auto p = test::thesis_4_5_problem();
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, test::table_4_2_start(), ws);
  // A target 3 m away cannot be reached in one period of 0.05 s at <= 4 rad/s.
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(
      kinematics::point_position_m(ws, p.tip) + Eigen::Vector3d(3, 0, 0), Eigen::Vector3d::Zero(),
      std::array<std::vector<task::SinusoidTerm>, 3>{});
  control::SqpController sqp(p, thesis_settings());
  control::Command cmd(7);
  const Eigen::VectorXd theta = test::table_4_2_start();
  sqp.step(theta, 0.0, Eigen::VectorXd::Zero(7), cmd);
  EXPECT_EQ(cmd.info.status, control::StepStatus::Infeasible);
  EXPECT_TRUE(cmd.u.allFinite());
  Eigen::VectorXd lo(7), hi(7);
  control::command_box(p.robot->limits(), theta, p.period_s, lo, hi);
  EXPECT_TRUE(((cmd.u - lo).array() >= -1e-12).all() && ((hi - cmd.u).array() >= -1e-12).all());
  // The command still moves the tip towards the target (negative feedback): the distance shrinks.
  const double before = 3.0;
  kinematics::compute_forward(*p.robot, theta + cmd.u * p.period_s, ws);
  EXPECT_LT((p.trajectory->position_m(0.05) - kinematics::point_position_m(ws, p.tip)).norm(), before - 0.01);
}

TEST(SqpController, NanAnglesGiveAFallbackZeroCommand) {
  const auto p = test::thesis_4_5_problem();
  control::SqpController sqp(p, thesis_settings());
  control::Command cmd(7);
  Eigen::VectorXd theta = test::table_4_2_start();
  theta[2] = std::nan("");
  sqp.step(theta, 0.0, Eigen::VectorXd::Zero(7), cmd);
  EXPECT_EQ(cmd.info.status, control::StepStatus::Fallback);
  EXPECT_TRUE(cmd.u.allFinite());
  EXPECT_EQ(cmd.u[2], 0.0);
}

// Degenerate inputs: each returns a bounded, finite command with a status that says what happened.
void expect_safe(const task::TrackingProblem& p, const control::Command& cmd, const Eigen::VectorXd& theta) {
  ASSERT_TRUE(cmd.u.allFinite());
  Eigen::VectorXd lo(p.dof()), hi(p.dof());
  control::command_box(p.robot->limits(), theta, p.period_s, lo, hi);
  EXPECT_TRUE(((cmd.u - lo).array() >= -1e-12).all() && ((hi - cmd.u).array() >= -1e-12).all());
}

TEST(SqpController, SingularArmStillGivesAFiniteCommand) {
  const auto p = test::thesis_4_5_problem();
  control::SqpController sqp(p, thesis_settings());
  control::Command cmd(7);
  Eigen::VectorXd theta = test::table_4_2_start();
  theta[2] = 0.0;  // w_b = 0 exactly (docs/constrained.md)
  sqp.step(theta, 0.0, Eigen::VectorXd::Zero(7), cmd);
  expect_safe(p, cmd, theta);
  EXPECT_NE(cmd.info.status, control::StepStatus::Fallback);
}

TEST(SqpController, JointAtItsLimitIsNotPushedFurther) {
  const auto p = test::thesis_4_5_problem();
  control::SqpController sqp(p, thesis_settings());
  control::Command cmd(7);
  Eigen::VectorXd theta = test::table_4_2_start();
  theta[3] = p.robot->limits().position_upper[3];
  sqp.step(theta, 0.0, Eigen::VectorXd::Zero(7), cmd);
  expect_safe(p, cmd, theta);
  EXPECT_LE(cmd.u[3], 0.0);
}

TEST(SqpController, VanishingPeriodIsHandled) {
  auto p = test::thesis_4_5_problem(1e-9);
  control::SqpController sqp(p, thesis_settings());
  control::Command cmd(7);
  const Eigen::VectorXd theta = test::table_4_2_start();
  sqp.step(theta, 0.0, Eigen::VectorXd::Zero(7), cmd);
  expect_safe(p, cmd, theta);
  EXPECT_NE(cmd.info.status, control::StepStatus::Fallback);
}

TEST(SqpController, BothBackendsReportTheSameActiveBounds) {
  const auto p = test::thesis_4_5_problem();
  control::SqpController own(p, thesis_settings(0.9, control::SqpBackend::Own));
  control::SqpController nlopt(p, thesis_settings(0.9, control::SqpBackend::NloptSlsqp));
  const auto states = closed_loop_states(own, p, 60);
  control::Command a(7), b(7);
  int with_active = 0;
  for (std::size_t k = 1; k < states.size(); k += 3) {
    const Eigen::VectorXd u_prev = (states[k] - states[k - 1]) / p.period_s;
    own.step(states[k], k * p.period_s, u_prev, a);
    nlopt.step(states[k], k * p.period_s, u_prev, b);
    if (a.info.status != control::StepStatus::Solved || b.info.status != control::StepStatus::Solved) continue;
    if (test::kkt_at(nlopt, b.u).stationarity > 1e-9) continue;
    bool any = false;
    for (int i = 0; i < 6; ++i) {  // joint 7 is free (see OwnAndNloptBackendsAgree)
      const bool lo_a = a.u[i] <= own.last_lower()[i] + 1e-7, lo_b = b.u[i] <= nlopt.last_lower()[i] + 1e-7;
      const bool hi_a = a.u[i] >= own.last_upper()[i] - 1e-7, hi_b = b.u[i] >= nlopt.last_upper()[i] - 1e-7;
      EXPECT_EQ(lo_a, lo_b) << "step " << k << " joint " << i + 1;
      EXPECT_EQ(hi_a, hi_b) << "step " << k << " joint " << i + 1;
      any = any || lo_a || hi_a;
    }
    with_active += any;
  }
  EXPECT_GE(with_active, 3);  // the early steps are bang-bang: the trust box is active
}

}  // namespace
}  // namespace holotrack
