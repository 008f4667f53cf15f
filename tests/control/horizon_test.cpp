// The receding-horizon SQP (control/horizon_problem.hpp, control/horizon_control.hpp) and the SQP objective terms:
// derivatives against central differences, the plan against every constraint of every stage, the one-stage program
// against the one-step SQP's own solver, and the guard's contract.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "holotrack/control/horizon_control.hpp"
#include "holotrack/control/joint_limit_potential.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

control::SqpSettings horizon_settings(int N, double eps) {
  control::SqpSettings s;
  s.alpha = 0.9;
  s.epsilon_radps = eps;
  s.horizon = N;
  return s;
}

// Central differences of F, c and the Jacobian along every variable, at a random plan near the start.
TEST(HorizonProblem, DerivativesMatchCentralDifferences) {
  for (const bool constrained : {false, true}) {
    SCOPED_TRACE(constrained ? "with the 4.5 constraint" : "no constraint");
    const auto problem = test::thesis_4_5_problem(0.05, constrained);
    auto s = horizon_settings(3, 0.5);
    s.smoothing_weight = 0.3;
    s.objective = {1.0, 0.7, 0.5, 0.2, 0.4};  // every term at once
    control::HorizonProblem nlp(problem, s);
    const int nv = nlp.variables(), ne = nlp.equalities();
    Eigen::VectorXd lower(nv), upper(nv), rl(nlp.rows()), ru(nlp.rows());
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uniform(-0.4, 0.4);
    Eigen::VectorXd u_prev(7);
    for (int i = 0; i < 7; ++i) u_prev[i] = uniform(rng);
    nlp.set_step(test::table_4_2_start(), 0.7, u_prev, lower, upper, rl, ru);
    Eigen::VectorXd U(nv);
    for (int i = 0; i < nv; ++i) U[i] = uniform(rng);
    Eigen::VectorXd grad(nv), c(ne), gp(nv), cp(ne), cm(ne);
    Eigen::MatrixXd J(ne, nv), Jp(ne, nv);
    nlp.evaluate(U, grad, c, J);
    // h = 1e-6: truncation h^2 |f'''| ~ 1e-12, rounding eps |f| / h ~ 1e-10 (|f|, |c| ~ 1).
    const double h = 1e-6;
    for (int j = 0; j < nv; ++j) {
      Eigen::VectorXd Up = U, Um = U;
      Up[j] += h, Um[j] -= h;
      const double fp = nlp.evaluate(Up, gp, cp, Jp), fm = nlp.evaluate(Um, gp, cm, Jp);
      EXPECT_NEAR(grad[j], (fp - fm) / (2 * h), 1e-8 + 1e-6 * std::abs(grad[j])) << "variable " << j;
      const Eigen::VectorXd dc = (cp - cm) / (2 * h);
      for (int r = 0; r < ne; ++r) EXPECT_NEAR(J(r, j), dc[r], 1e-8) << "row " << r << " variable " << j;
    }
  }
}

// Each objective term alone, against central differences of the stage objective in theta and u.
TEST(HorizonProblem, EveryObjectiveTermHasItsExactGradient) {
  const auto problem = test::thesis_4_5_problem(0.05, true);
  const control::SqpObjectiveWeights terms[] = {{1, 0, 0, 0, 0}, {0, 1, 0, 0, 0}, {0, 0, 1, 0, 0}, {0, 0, 0, 1, 0},
                                                {0, 0, 0, 0, 1}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-0.3, 0.3);
  for (const auto& w : terms) {
    auto s = horizon_settings(1, 0.5);
    s.objective = w;
    control::HorizonProblem nlp(problem, s);
    Eigen::VectorXd theta = test::table_4_2_start(), u(7);
    for (int i = 0; i < 7; ++i) theta[i] += uniform(rng), u[i] = uniform(rng);
    Eigen::VectorXd gt(7), gu(7), a(7), b(7);
    nlp.stage_objective(theta, u, gt, gu);
    const double h = 1e-6;
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd tp = theta, tm = theta, up = u, um = u;
      tp[j] += h, tm[j] -= h, up[j] += h, um[j] -= h;
      const double dt = (nlp.stage_objective(tp, u, a, b) - nlp.stage_objective(tm, u, a, b)) / (2 * h);
      const double du = (nlp.stage_objective(theta, up, a, b) - nlp.stage_objective(theta, um, a, b)) / (2 * h);
      EXPECT_NEAR(gt[j], dt, 1e-8 + 1e-6 * std::abs(dt)) << "theta " << j;
      EXPECT_NEAR(gu[j], du, 1e-8 + 1e-6 * std::abs(du)) << "u " << j;
    }
  }
  // The joint-limit term is -beta of Table 3.4 and the velocity term |u|^2: their values, in closed form.
  auto s = horizon_settings(1, 0.5);
  s.objective = {0, 0, 2.0, 0.5};
  control::HorizonProblem nlp(problem, s);
  Eigen::VectorXd gt(7), gu(7), u = Eigen::VectorXd::Constant(7, 0.2);
  const Eigen::VectorXd theta = test::table_4_2_start();
  EXPECT_NEAR(nlp.stage_objective(theta, u, gt, gu),
              -2.0 * control::joint_limit_potential(problem.robot->limits(), theta) + 0.5 * u.squaredNorm(), 1e-15);
  // The relative index against the foundation's relative_manipulability of the tip's position Jacobian.
  s.objective = {0, 0, 0, 0, 1.0};
  control::HorizonProblem relative(problem, s);
  kinematics::Workspace ws(*problem.robot);
  kinematics::compute_forward(*problem.robot, theta, ws);
  kinematics::Matrix6X J(6, 7);
  kinematics::point_jacobian(*problem.robot, ws, problem.tip, J);
  const double wn = manipulability::relative_manipulability(J.topRows<3>(), manipulability::chain_length_m(*problem.robot, problem.tip));
  EXPECT_NEAR(relative.stage_objective(theta, u, gt, gu), -wn, 1e-12 * wn);
}

// With N = 1 the program is the one-step SQP's (eq 3.83): both solvers give the same command.
TEST(HorizonSqp, OneStageAgreesWithTheOneStepSqp) {
  const auto problem = test::thesis_4_5_problem();
  auto s = horizon_settings(1, 0.5);
  s.objective = {1.0, 0.0, 0.0, 0.0};
  control::HorizonSqpController horizon(problem, s);
  control::SqpController one_step(problem, s);
  Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7);
  control::Command a(7), b(7);
  int compared = 0;
  for (int k = 0; k < 60; ++k) {
    horizon.step(theta, k * problem.period_s, u, a);
    one_step.step(theta, k * problem.period_s, u, b);
    if (a.info.status == control::StepStatus::Solved && b.info.status == control::StepStatus::Solved) {
      // Both converge to |c| <= 1e-10 and a KKT step below 1e-7 rad/s; 1e-6 rad/s covers both.
      // Compared through the one-step SQP's own program (SqpStepProblem), not the horizon's: the same objective to
      // 1e-10, never worse than the one-step solver's by more than 1e-12 (both feasible to 1e-10). Not u itself: eq 3.83 is flat along a direction of the feasible set here,
      // |f_a - f_b| < 1e-15 measured at |u_a - u_b| up to 1.3e-4 rad/s, so u is defined only to ~1e-4 by either
      // solver's stopping test; 1e-3 rad/s bounds that.
      Eigen::VectorXd g(7), cc(4);
      Eigen::MatrixXd JJ(4, 7);
      const double fa = one_step.step_problem().evaluate(a.u, g, cc, JJ);
      EXPECT_LT(cc.lpNorm<Eigen::Infinity>(), 1e-10);
      const double fb = one_step.step_problem().evaluate(b.u, g, cc, JJ);
      EXPECT_LE(fa, fb + 1e-12) << "step " << k;  // measured: f_a - f_b in [-1.1e-11, 6e-14]
      EXPECT_NEAR(fa, fb, 1e-10) << "step " << k;
      EXPECT_LT((a.u - b.u).lpNorm<Eigen::Infinity>(), 1e-3) << "step " << k;
      ++compared;
    }
    u = b.u;
    theta += problem.period_s * u;
  }
  EXPECT_GE(compared, 50);
}

// The plan of a converged step meets every stage's equalities, bounds and rows (checked here from their definitions,
// not from the solver's residuals), and u_0 is the command.
TEST(HorizonSqp, PlanMeetsEveryStageConstraint) {
  const auto problem = test::thesis_4_5_problem();
  const int N = 8;
  auto s = horizon_settings(N, 0.1);
  control::HorizonSqpController c(problem, s);
  Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7);
  control::Command cmd(7);
  const auto& limits = problem.robot->limits();
  kinematics::Workspace ws(*problem.robot);
  int checked = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = k * problem.period_s;
    c.step(theta, t, u, cmd);
    if (cmd.info.status == control::StepStatus::Solved) {
      const Eigen::VectorXd& U = c.plan();
      EXPECT_LT((U.head(7) - cmd.u).lpNorm<Eigen::Infinity>(), 1e-12);
      Eigen::VectorXd th = theta, prev = u;
      for (int j = 0; j < N; ++j) {
        const Eigen::VectorXd uj = U.segment(7 * j, 7);
        th += problem.period_s * uj;
        kinematics::compute_forward(*problem.robot, th, ws);
        Eigen::Vector3d pd, vd;
        problem.trajectory->evaluate(t + (j + 1) * problem.period_s, pd, vd);
        EXPECT_LT((pd - kinematics::point_position_m(ws, problem.tip)).lpNorm<Eigen::Infinity>(), 1e-9) << k << "/" << j;
        for (int i = 0; i < 7; ++i) {
          EXPECT_LE(std::abs(uj[i]), limits.velocity_max[i] + 1e-9);
          EXPECT_LE(std::abs(uj[i] - prev[i]), s.epsilon_radps + 1e-9) << k << "/" << j << " joint " << i;
          EXPECT_LE(th[i], limits.position_upper[i] + 1e-9);
          EXPECT_GE(th[i], limits.position_lower[i] - 1e-9);
        }
        prev = uj;
      }
      ++checked;
    }
    u = cmd.u;
    theta += problem.period_s * u;
  }
  EXPECT_GE(checked, 70);
}

TEST(HorizonSqp, GuardsItsOutputWhateverTheInput) {
  const auto problem = test::thesis_4_5_problem();
  control::MethodSpec m;
  m.kind = control::MethodKind::Sqp;
  m.sqp = horizon_settings(5, 0.2);
  auto c = control::make_controller(problem, m);
  EXPECT_EQ(c->name(), "sqp-horizon-5");
  control::Command cmd(7);
  Eigen::VectorXd theta = test::table_4_2_start();
  // NaN angle: Fallback, u = 0.
  Eigen::VectorXd bad = theta;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  c->step(bad, 0.0, Eigen::VectorXd::Zero(7), cmd);
  EXPECT_EQ(cmd.info.status, control::StepStatus::Fallback);
  EXPECT_TRUE(cmd.u.allFinite());
  // A NaN previous command and a joint past its upper limit: finite, inside the velocity limits, moving back.
  const auto& limits = problem.robot->limits();
  theta[1] = limits.position_upper[1] + 0.05;
  Eigen::VectorXd u_prev = Eigen::VectorXd::Constant(7, std::numeric_limits<double>::quiet_NaN());
  c->step(theta, 0.0, u_prev, cmd);
  EXPECT_TRUE(cmd.u.allFinite());
  for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(cmd.u[i]), limits.velocity_max[i] * (1 + 1e-12));
  EXPECT_LE(cmd.u[1], 0.0);
  // The one-step NLopt backend runs eq 3.83 only: a horizon with it is refused at configuration.
  m.sqp.backend = control::SqpBackend::NloptSlsqp;
  EXPECT_THROW(control::make_controller(problem, m), Error);
}

TEST(HorizonSqp, RefusesWhatTheProgramDoesNotModel) {
  // The N-stage program has position rows, holonomic constraints without feedback and nothing else; each of the
  // features it lacks is refused naming its key, while the one-step SQP takes the same problem.
  control::MethodSpec m;
  m.kind = control::MethodKind::Sqp;
  m.sqp = horizon_settings(5, 0.2);
  const auto expect_refused = [&](const task::TrackingProblem& p, const std::string& key) {
    try {
      control::make_controller(p, m);
      ADD_FAILURE() << "accepted a problem with " << key;
    } catch (const Error& e) {
      EXPECT_EQ(e.where().key, key);
    }
    control::MethodSpec one_step = m;
    one_step.sqp.horizon = 1;
    EXPECT_NO_THROW(control::make_controller(p, one_step)) << key;
  };
  auto feedback = test::thesis_4_5_problem();
  feedback.constraint_feedback_per_s = 4.0;
  expect_refused(feedback, "task.constraint_feedback_per_s");
  auto pose = test::thesis_4_5_problem();
  pose.position_only = false;
  expect_refused(pose, "task.position_only");
  auto rcm = test::thesis_4_5_problem(0.05, false);
  task::RemoteCentre centre;
  centre.shaft_start = rcm.robot->point_on_frame("p1", 7, Eigen::Vector3d::Zero());
  centre.shaft_end = rcm.robot->point_on_frame("p2", 7, Eigen::Vector3d(0.0, 0.0, 0.25));
  centre.trocar_m = Eigen::Vector3d(0.8, -0.2, 0.3);
  rcm.remote_centre = centre;
  expect_refused(rcm, "task.remote_centre");
}

}  // namespace
}  // namespace holotrack
