// The receding-horizon SQP (control/horizon_problem.hpp, control/sqp_control.hpp) and the SQP objective terms:
// derivatives against central differences, the plan against every constraint of every stage, the one-stage program
// against the one-step SQP's own solver, and the guard's contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "holotrack/control/constraint_feedback.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/control/joint_limit_potential.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/control/orientation_reference.hpp"
#include "holotrack/error.hpp"
#include "holotrack/geometry/fcl_distance.hpp"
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

// The 4.5 problem with every row a stage can have: full pose (held orientation), the 4.5 constraint with a moving
// v_d and the constraint feedback, and a remote centre on the last link (the trocar 0.1 m along its shaft's line).
task::TrackingProblem every_row_problem() {
  auto p = test::thesis_4_5_problem();
  p.position_only = false;
  p.constraint_feedback_per_s = 4.0;
  auto& vd = p.constraints.front().vd;  // rheonomic: 0.01 + 0.02 sin(2 t) m/s
  vd.offset = Eigen::VectorXd::Constant(1, 0.01);
  vd.amplitude = Eigen::VectorXd::Constant(1, 0.02);
  vd.omega_radps = 2.0;
  task::RemoteCentre centre;
  centre.shaft_start = p.robot->point_on_frame("p1", 7, Eigen::Vector3d::Zero());
  centre.shaft_end = p.robot->point_on_frame("p2", 7, Eigen::Vector3d(0.0, 0.0, 0.25));
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, test::table_4_2_start(), ws);
  centre.trocar_m = kinematics::point_position_m(ws, centre.shaft_start) +
                    kinematics::point_rotation(ws, centre.shaft_start) * Eigen::Vector3d(0.003, -0.002, 0.1);
  p.remote_centre = centre;
  return p;
}

// Central differences of F, c and the Jacobian along every variable, at a random plan near the start: the whole
// lower block-triangular Jacobian of all stages (and its zero upper part), with every kind of row on.
// Every kind of row at N = 1 (eq 3.83-3.85 with the features), 5 and 10; the simpler variants at N = 3.
TEST(HorizonProblem, DerivativesMatchCentralDifferences) {
  for (const int variant : {0, 1, 2})
    for (const int N : variant == 2 ? std::vector<int>{1, 5, 10} : std::vector<int>{3}) {
      SCOPED_TRACE(variant == 0   ? "no constraint"
                   : variant == 1 ? "with the 4.5 constraint"
                                  : "full pose, constraint, feedback, RCM");
      SCOPED_TRACE(N);
      const auto problem = variant == 2 ? every_row_problem() : test::thesis_4_5_problem(0.05, variant == 1);
      auto s = horizon_settings(N, 0.5);
      s.smoothing_weight = 0.3;
      s.objective = {.thesis = 1.0,
                     .tip_manipulability = 0.7,
                     .joint_limit_distance = 0.5,
                     .velocity_norm = 0.2,
                     .relative_manipulability = 0.4};  // every term at once
      if (variant == 2) {  // and the practitioner's settings, which move the targets, not the derivatives
        s.latency_s = 0.01;
        s.tracking_gain_per_s = 4.0;
      }
      control::HorizonProblem nlp(problem, s);
      const int nv = nlp.variables(), ne = nlp.equalities();
      if (variant == 2) {
        ASSERT_EQ(nlp.stage_equalities(), 6 + 1 + 2);
      }
      Eigen::VectorXd lower(nv), upper(nv);
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> uniform(-0.4, 0.4);
      Eigen::VectorXd u_prev(7);
      for (int i = 0; i < 7; ++i) u_prev[i] = uniform(rng);
      nlp.set_step(test::table_4_2_start(), 0.7, u_prev, lower, upper);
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

// The stage structure the SQP's stagewise Hessian model relies on (solvers::StageStructure): the objective's gradient
// is the quadratic terms' (Q U less 2 w_s u_prev on u_0) plus the suffix sums of the stage gradients G, and stage k's
// Jacobian blocks left of the diagonal are equal. The gradient itself is checked against central differences above;
// relative 1e-12 here (the same sums in another order).
TEST(HorizonProblem, StageGradientsAndJacobianBlocksFollowTheStageStructure) {
  const auto problem = every_row_problem();
  for (const int N : {1, 2, 5}) {
    SCOPED_TRACE(N);
    auto s = horizon_settings(N, 0.5);
    s.smoothing_weight = 0.3;
    s.objective = {.thesis = 1.0, .tip_manipulability = 0.7, .joint_limit_distance = 0.5, .velocity_norm = 0.2};
    control::HorizonProblem nlp(problem, s);
    const int n = 7, nv = nlp.variables(), me = nlp.stage_equalities();
    const solvers::StageStructure expected{N, n, me, 0};
    EXPECT_TRUE(nlp.stage_structure() == expected);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> uniform(-0.4, 0.4);
    Eigen::VectorXd u_prev(n), lower(nv), upper(nv), U(nv), grad(nv), c(nlp.equalities());
    for (int i = 0; i < n; ++i) u_prev[i] = uniform(rng);
    for (int i = 0; i < nv; ++i) U[i] = uniform(rng);
    nlp.set_step(test::table_4_2_start(), 0.7, u_prev, lower, upper);
    Eigen::MatrixXd J(nlp.equalities(), nv), G(n, N);
    nlp.evaluate(U, grad, c, J);
    nlp.stage_objective_gradients(G);
    Eigen::VectorXd expected_grad = nlp.quadratic_hessian() * U;
    expected_grad.head(n) -= 2.0 * s.smoothing_weight * u_prev;
    for (int j = 0; j < N; ++j)
      for (int k = j; k < N; ++k) expected_grad.segment(j * n, n) += G.col(k);
    EXPECT_LE((grad - expected_grad).lpNorm<Eigen::Infinity>(), 1e-12 * grad.lpNorm<Eigen::Infinity>());
    EXPECT_GT(G.norm(), 1e-3);  // the stage terms are there to check
    for (int k = 1; k < N; ++k)
      for (int j = 1; j < k; ++j)
        EXPECT_EQ(J.block(k * me, j * n, me, n), J.block(k * me, 0, me, n)) << "stage " << k << " block " << j;
  }
}

task::TrackingProblem obstacle_problem() { return test::thesis_4_5_obstacle_problem(); }

// The stage inequalities h_k,i = d_i(theta_k+1) - d_s: values against FCL's distance at theta_k+1 (a second library),
// the Jacobian (lower block-triangular, zero above) against central differences, and the equality part unchanged.
TEST(HorizonProblem, DistanceInequalitiesMatchFclAndCentralDifferences) {
  const auto problem = obstacle_problem();
  const auto& set = problem.obstacles;
  control::HorizonProblem nlp(problem, horizon_settings(4, 0.5));
  const int nv = nlp.variables(), ne = nlp.equalities(), ni = nlp.inequalities(), pairs = set.pairs();
  ASSERT_EQ(pairs, 4);
  ASSERT_EQ(ni, 4 * 4);
  Eigen::VectorXd lower(nv), upper(nv);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-0.4, 0.4);
  const Eigen::VectorXd u_prev = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd theta = test::table_4_2_start();
  nlp.set_step(theta, 0.3, u_prev, lower, upper);
  Eigen::VectorXd U(nv);
  for (int i = 0; i < nv; ++i) U[i] = uniform(rng);
  Eigen::VectorXd grad(nv), c(ne), h(ni), gp(nv), cp(ne), hp(ni), hm(ni), grad0(nv), c0(ne);
  Eigen::MatrixXd J(ne, nv), Jp(ne, nv), H(ni, nv), Hp(ni, nv), J0(ne, nv);
  const double f = nlp.evaluate_all(U, grad, c, J, h, H);
  const double f0 = nlp.evaluate(U, grad0, c0, J0);  // the equality part is the same with or without h
  EXPECT_EQ(f, f0);
  EXPECT_EQ((grad - grad0).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ((c - c0).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ((J - J0).lpNorm<Eigen::Infinity>(), 0.0);
  // Values: FCL's distance of each body to each obstacle at theta_k+1 = theta + T (u_0 + ... + u_k).
  kinematics::Workspace ws(*problem.robot);
  Eigen::VectorXd theta_next = theta;
  double max_value_err = 0.0;
  int compared = 0;
  for (int k = 0; k < nlp.stages(); ++k) {
    theta_next += problem.period_s * U.segment(k * 7, 7);
    kinematics::compute_forward(*problem.robot, theta_next, ws);
    for (int i = 0; i < pairs; ++i) {
      const double d = h[k * pairs + i] + set.min_distance_m;
      ASSERT_TRUE(std::isfinite(d));
      if (d <= 1e-3) continue;  // FCL answers for separated shapes only (geometry/fcl_distance.hpp)
      ++compared;
      const auto& body = set.bodies[static_cast<std::size_t>(i) / set.obstacles.size()];
      const auto& obstacle = set.obstacles[static_cast<std::size_t>(i) % set.obstacles.size()];
      const double fcl =
          geometry::fcl_body_distance(kinematics::point_position_m(ws, body.from),
                                      kinematics::point_position_m(ws, body.to), body.radius_m, obstacle.shape);
      max_value_err = std::max(max_value_err, std::abs(h[k * pairs + i] - (fcl - set.min_distance_m)));
    }
  }
  EXPECT_GE(compared, 8);
  EXPECT_LT(max_value_err, 1e-6);  // FCL's own accuracy, as in tests/geometry
  // Jacobian: a step of 1e-6 rad/s moves theta by 5e-8 rad; truncation ~ step^2 |d'''| ~ 1e-12, rounding
  // eps |d| / step ~ 1e-10 (|d| ~ 0.1 m): 1e-8 leaves a margin of 100.
  const double step = 1e-6;
  double max_jac_err = 0.0, max_upper = 0.0;
  for (int j = 0; j < nv; ++j) {
    Eigen::VectorXd Up = U, Um = U;
    Up[j] += step, Um[j] -= step;
    nlp.evaluate_all(Up, gp, cp, Jp, hp, Hp);
    nlp.evaluate_all(Um, gp, cp, Jp, hm, Hp);
    const Eigen::VectorXd dh = (hp - hm) / (2 * step);
    for (int r = 0; r < ni; ++r) {
      EXPECT_NEAR(H(r, j), dh[r], 1e-8) << "row " << r << " variable " << j;
      max_jac_err = std::max(max_jac_err, std::abs(H(r, j) - dh[r]));
      if (j / 7 > r / pairs) max_upper = std::max(max_upper, std::abs(H(r, j)));  // stage k reaches u_0..u_k only
    }
  }
  EXPECT_EQ(max_upper, 0.0);
  std::printf(
      "[ max err  ] horizon distance rows: values vs FCL %g m (%d of %d separated), Jacobian vs central differences "
      "%g m/(rad/s)\n",
      max_value_err, compared, ni, max_jac_err);
}

// Each objective term alone, against central differences of the stage objective in theta and u.
TEST(HorizonProblem, EveryObjectiveTermHasItsExactGradient) {
  const auto problem = test::thesis_4_5_problem(0.05, true);
  const control::SqpObjectiveWeights terms[] = {{.thesis = 1},
                                                {.thesis = 0, .tip_manipulability = 1},
                                                {.thesis = 0, .joint_limit_distance = 1},
                                                {.thesis = 0, .velocity_norm = 1},
                                                {.thesis = 0, .relative_manipulability = 1}};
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
  const double wn = manipulability::relative_manipulability(
      J.topRows<3>(), manipulability::chain_length_m(*problem.robot, problem.tip));
  EXPECT_NEAR(relative.stage_objective(theta, u, gt, gu), -wn, 1e-12 * wn);
}

// The joint-limit rows of stage k (theta_k+1, k = 1..N-1) and the terminal braking rows keep k margin and N margin
// inside the limits, margin = 1e-6 + epsilon velocity_lag_s (written out here from the settings' definition); a
// joint already inside that margin may not move further out (the side is 0).
TEST(HorizonProblem, JointLimitRowsKeepAMarginThatGrowsWithTheStage) {
  const auto problem = test::thesis_4_5_problem();
  const int N = 6, n = 7;
  auto s = horizon_settings(N, 0.1);
  s.velocity_lag_s = 0.03;
  control::HorizonProblem nlp(problem, s);
  const auto& limits = problem.robot->limits();
  Eigen::VectorXd theta = test::table_4_2_start(), lower(N * n), upper(N * n);
  theta[2] = limits.position_upper[2] - 0.004;  // joint 3 inside stage 2's margin (2 x 0.003) but not stage 1's
  nlp.set_step(theta, 0.0, Eigen::VectorXd::Zero(n), lower, upper);
  const double margin = 1e-6 + 0.1 * 0.03;
  const int trust = (N - 1) * n;
  for (int k = 1; k <= N; ++k)
    for (int i = 0; i < n; ++i) {
      const int r = k < N ? trust + (k - 1) * n + i : 2 * trust + i;  // the terminal row for k = N
      const double m = margin * k;
      EXPECT_DOUBLE_EQ(nlp.row_upper()[r], std::max(limits.position_upper[i] - m - theta[i], 0.0)) << k << "/" << i;
      EXPECT_DOUBLE_EQ(nlp.row_lower()[r], std::min(limits.position_lower[i] + m - theta[i], 0.0)) << k << "/" << i;
    }
  EXPECT_GT(nlp.row_upper()[trust + 2], 0.0);                          // stage 1: 0.003 of room left
  EXPECT_EQ(nlp.row_upper()[trust + n + 2], 0.0);                      // stage 2: no further out
  for (int r = 0; r < trust; ++r) EXPECT_EQ(nlp.row_upper()[r], 0.1);  // the trust rows are not tightened
}

// The terminal rows' b (braking_coefficient_s) against braking simulated step by step: from every speed u in
// [0, v_max] the commands u - epsilon, u - 2 epsilon, ... travel at most b u beyond theta_N, and the plan shifted by
// one stage whose new last stage brakes (u - epsilon) keeps the terminal row with the margin m to spare. b is the
// least such coefficient: at u = v_max one of the two rules (the shift, or the continuous bound T u^2 / (2 epsilon)
// of the braking distance) holds with equality, in every case.
TEST(HorizonProblem, BrakingRowsBoundTheBrakingDistanceAndHoldAfterTheShift) {
  const double T = 0.05;
  for (const double v : {2.0, 4.0})
    for (const double eps : {0.05, 0.1, 0.2, 0.5, 1.0})
      for (const double m : {0.0, 1e-6, 3e-3}) {
        const double b = control::braking_coefficient_s(T, v, eps, m);
        for (int j = 0; j <= 1000; ++j) {
          const double u = v * j / 1000.0;
          double distance = 0.0;
          for (double w = u - eps; w > 0.0; w -= eps) distance += T * w;
          EXPECT_LE(distance, b * u + 1e-12) << v << " " << eps << " " << u;
          EXPECT_LE(T * u * u / (2.0 * eps), b * u + 1e-12) << v << " " << eps << " " << u;  // its continuous bound
          EXPECT_LE(T * (u - eps) + b * (u - eps) + m, b * u + 1e-12) << v << " " << eps << " " << u;
        }
        // b is not larger than it must be: 1e-9 less breaks, in every case, the shift rule at v_max or the bound
        // the rows are derived from, T u^2 / (2 epsilon) <= b u, at u = v_max.
        const double smaller = b - 1e-9;
        EXPECT_TRUE(T * (v - eps) + smaller * (v - eps) + m > smaller * v || T * v * v / (2.0 * eps) > smaller * v)
            << v << " " << eps << " " << m;
      }
}

// An arm whose joint velocity follows the command through a 10 Hz first-order loop (the kinematic plant of
// examples/horizon_scleronomic.yaml, integrated exactly here) ends each period off the plan's prediction. At N = 20
// and epsilon = 0.1 the plan brakes joint 3 towards its limit at the trust box's full rate, on the edge of its rows:
// without the margin the lag makes steps fail (infeasible or inaccurate) from t = 1.05 s; with velocity_lag_s above
// the loop's time constant (0.016 s) every step of the first 2.5 s solves, and no joint leaves its range.
TEST(HorizonSqp, StaysFeasibleOnAnArmThatLags) {
  const auto problem = test::thesis_4_5_problem();
  const auto& limits = problem.robot->limits();
  const double T = problem.period_s, tau = 1.0 / (2.0 * std::numbers::pi * 10.0);
  struct Run {
    int failed = 0;      // steps not solved
    bool inside = true;  // every joint within its range at every period's end
  };
  auto run = [&](int N, double lag_s) {
    auto s = horizon_settings(N, 0.1);
    s.smoothing_weight = 0.01;
    s.tolerance = 1e-6;  // the example's settings
    s.velocity_lag_s = lag_s;
    control::SqpController c(problem, s);
    Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7), v = u;
    control::Command cmd(7);
    Run r;
    for (int k = 0; k < 50; ++k) {
      c.step(theta, k * T, u, cmd);
      if (cmd.info.status != control::StepStatus::Solved) ++r.failed;
      u = cmd.u;
      // v' = (u - v) / tau with u held for T: the exact solution.
      const double decay = std::exp(-T / tau);
      theta += T * u + tau * (1.0 - decay) * (v - u);
      v = u + decay * (v - u);
      r.inside = r.inside && (theta.array() <= limits.position_upper.array() + 1e-9).all() &&
                 (theta.array() >= limits.position_lower.array() - 1e-9).all();
    }
    return r;
  };
  EXPECT_GT(run(20, 0.0).failed, 3);                                     // the failure this guards against
  const Run long_horizon = run(20, 0.03), short_horizon = run(5, 0.03);  // N = 5: the braking rows' shift rule
  EXPECT_EQ(long_horizon.failed, 0);
  EXPECT_TRUE(long_horizon.inside);
  EXPECT_EQ(short_horizon.failed, 0);
  EXPECT_TRUE(short_horizon.inside);
}

// reset() starts a new run: after a run of its own, a reset controller gives a fresh controller's commands to the last
// bit (its quasi-Newton model and its QP subproblems' warm starts forgotten), on a loop whose arm lags the command so
// that each step iterates. A warm start kept from the first run changes the commands by rounding, and a plan kept by
// the shift makes that grow.
TEST(HorizonSqp, ResetRepeatsAFreshControllersRun) {
  const auto problem = test::thesis_4_5_problem();
  auto s = horizon_settings(10, 0.1);
  s.smoothing_weight = 0.01;
  s.tolerance = 1e-8;
  const auto run = [&](control::SqpController& c, double start_offset_rad) {
    Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7), v = u;
    theta.array() += start_offset_rad;
    std::vector<Eigen::VectorXd> commands;
    control::Command cmd(7);
    for (int k = 0; k < 30; ++k) {
      c.step(theta, k * problem.period_s, u, cmd);
      commands.push_back(cmd.u);
      u = cmd.u;
      theta += problem.period_s * (0.5 * (u + v));  // the arm reaches the new command halfway through the period
      v = u;
    }
    return commands;
  };
  control::SqpController fresh(problem, s), reused(problem, s);
  const auto expected = run(fresh, 0.0);
  run(reused, 0.05);  // another run first
  reused.reset();
  const auto commands = run(reused, 0.0);
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(commands[k], expected[k]) << "step " << k;
}

// The stagewise Hessian model is the one the solver runs: on a loop whose arm lags the command (so that each step
// iterates), N = 10 at 1e-8 takes fewer SQP iterations with it than with the dense model, every step solved by both.
// Measured 187 against 503 iterations over 59 steps. Without the stage gradients' swap after an accepted step the
// stagewise count was 1,831 (steps unsolved), without the model's assembly into B 339: the 0.6 threshold catches both.
TEST(HorizonSqp, StagewiseModelTakesFewerIterationsThanTheDenseOne) {
  const auto problem = test::thesis_4_5_problem();
  const auto iterations = [&](bool stagewise) {
    auto s = horizon_settings(10, 0.1);
    s.smoothing_weight = 0.01;
    s.tolerance = 1e-8;
    s.stagewise_hessian = stagewise;
    control::SqpController c(problem, s);
    Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7), v = u;
    control::Command cmd(7);
    int total = 0;
    for (int k = 0; k < 60; ++k) {
      c.step(theta, k * problem.period_s, u, cmd);
      EXPECT_EQ(cmd.info.status, control::StepStatus::Solved) << "step " << k << (stagewise ? " stagewise" : " dense");
      if (k > 0) total += cmd.info.iterations;  // the first step is a cold start
      u = cmd.u;
      theta += problem.period_s * (0.5 * (u + v));  // the arm reaches the new command halfway through the period
      v = u;
    }
    return total;
  };
  const int stagewise = iterations(true), dense = iterations(false);
  std::printf("[ measured ] N = 10, 1e-8: %d iterations over 59 steps with the stagewise model, %d with the dense\n",
              stagewise, dense);
  EXPECT_LT(stagewise, 0.6 * dense);  // measured 187 against 503
}

// The plan of a converged step meets every stage's equalities, bounds and rows (checked here from their definitions,
// not from the solver's residuals), and u_0 is the command.
TEST(HorizonSqp, PlanMeetsEveryStageConstraint) {
  const auto problem = test::thesis_4_5_problem();
  const int N = 8;
  auto s = horizon_settings(N, 0.1);
  control::SqpController c(problem, s);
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
        EXPECT_LT((pd - kinematics::point_position_m(ws, problem.tip)).lpNorm<Eigen::Infinity>(), 1e-9)
            << k << "/" << j;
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

// With the features on, a converged plan meets every stage's rows, each checked from its definition with the
// kinematics alone: the RPY error against the orientation held from the first step, the trocar's distance from the
// shaft's line, and D V_c of the constraint point (from its Jacobian, in F_c) against the feedback law of
// docs/methods.md ("Receding-horizon SQP", item 7) driven by a ConstraintDrift fed the same angles. The angles carry
// 0.1 mrad of deterministic noise per step so that the constraint drifts and every r_k differs from v_d.
TEST(HorizonSqp, PlanMeetsEveryStageRowOfEachFeature) {
  auto pose = every_row_problem();  // full pose alone
  pose.constraints.clear();
  pose.remote_centre.reset();
  auto feedback = every_row_problem();  // position and the rheonomic constraint with feedback
  feedback.position_only = true;
  feedback.remote_centre.reset();
  auto rcm = every_row_problem();  // position and the remote centre
  rcm.position_only = true;
  rcm.constraints.clear();
  // (All three at once leave one degree of freedom on the 4.9 path and its steps are infeasible.)
  const std::pair<const char*, task::TrackingProblem> cases[] = {
      {"full pose", pose}, {"constraint feedback", feedback}, {"remote centre", rcm}};
  for (const auto& [name, problem] : cases) {
    SCOPED_TRACE(name);
    const int N = 6;
    const double T = problem.period_s, k_c = problem.constraint_gain_per_s();
    control::SqpController c(problem, horizon_settings(N, 0.5));
    control::ConstraintDrift drift(problem);
    kinematics::Workspace ws(*problem.robot);
    Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7);
    kinematics::compute_forward(*problem.robot, theta, ws);
    const Eigen::Vector3d held_rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(ws, problem.tip));
    control::Command cmd(7);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> noise(-1e-4, 1e-4);
    kinematics::Matrix6X Jc(6, 7);
    int checked = 0;
    double largest_correction = 0.0;
    int unclipped = 0;
    for (int k = 0; k < 40; ++k) {
      const double t = k * T;
      c.step(theta, t, u, cmd);
      kinematics::compute_forward(*problem.robot, theta, ws);
      drift.update(ws, t);
      if (cmd.info.status == control::StepStatus::Solved) {
        const Eigen::VectorXd& U = c.plan();
        Eigen::VectorXd th = theta, delta = drift.drift();
        for (int j = 0; j < N; ++j) {
          const Eigen::VectorXd uj = U.segment(7 * j, 7);
          th += T * uj;
          kinematics::compute_forward(*problem.robot, th, ws);
          if (!problem.position_only) {
            const Eigen::Vector3d rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(ws, problem.tip));
            for (int i = 0; i < 3; ++i)
              EXPECT_LT(std::abs(control::wrap_angle(held_rpy[i] - rpy[i])), 1e-9) << k << "/" << j;
          }
          if (problem.remote_centre) {  // |(c - p1) x axis|: the trocar's distance from the shaft's line
            const Eigen::Vector3d p1 = kinematics::point_position_m(ws, problem.remote_centre->shaft_start);
            const Eigen::Vector3d p2 = kinematics::point_position_m(ws, problem.remote_centre->shaft_end);
            EXPECT_LT((problem.remote_centre->trocar_m - p1).cross((p2 - p1).normalized()).norm(), 1e-9)
                << k << "/" << j;
          }
          for (const auto& hc : problem.constraints) {  // one constraint of one row here
            kinematics::point_jacobian(*problem.robot, ws, hc.point, Jc);
            const Eigen::Matrix3d R = kinematics::point_rotation(ws, hc.point);
            Eigen::Matrix<double, 6, 1> V;
            V.head<3>() = R.transpose() * (Jc.topRows<3>() * uj);
            V.tail<3>() = R.transpose() * (Jc.bottomRows<3>() * uj);
            const double DVc = (hc.D * V)[0];
            Eigen::VectorXd vd(1), integral(1);
            hc.vd.evaluate(t + (j + 1) * T, vd);
            hc.vd.integrate(t + j * T, t + (j + 1) * T, integral);
            const double correction = std::clamp(k_c * delta[0], -0.005, 0.005);
            largest_correction = std::max(largest_correction, std::abs(correction));
            unclipped += std::abs(k_c * delta[0]) > 1e-5 && std::abs(k_c * delta[0]) < 0.005;
            const double r = (vd[0] + k_c * integral[0] + correction) / (1.0 + k_c * T);
            EXPECT_NEAR(DVc, r, 1e-9) << k << "/" << j;
            delta[0] += integral[0] - T * DVc;  // the drift the plan leaves at the next stage
          }
        }
        ++checked;
      }
      u = cmd.u;
      theta += T * u;
      for (int i = 0; i < 7; ++i) theta[i] += noise(rng);
    }
    EXPECT_GE(checked, 15);
    if (!problem.constraints.empty()) {
      EXPECT_GT(largest_correction, 1e-5);  // the feedback was exercised (m/s)
      EXPECT_GT(unclipped, 10);             // below its clip too
    }
    std::printf("[ measured ] %s: %d of 40 plans checked, largest correction %.3g m/s, %d stages unclipped\n", name,
                checked, largest_correction, unclipped);
  }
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
  // The NLopt backend runs the same program (rows as inequalities): its command is guarded the same way.
  m.sqp.backend = control::SqpBackend::NloptSlsqp;
  auto nlopt = control::make_controller(problem, m);
  nlopt->step(theta, 0.0, u_prev, cmd);
  EXPECT_TRUE(cmd.u.allFinite());
  for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(cmd.u[i]), limits.velocity_max[i] * (1 + 1e-12));
  EXPECT_LE(cmd.u[1], 0.0);
}

TEST(HorizonSqp, TakesEveryRowAndObstacles) {
  // Full pose, the remote centre and the constraint feedback (every_row_problem has all three), and enforced
  // obstacles (the distance inequalities of every stage) are all taken.
  control::MethodSpec m;
  m.kind = control::MethodKind::Sqp;
  m.sqp = horizon_settings(5, 0.2);
  EXPECT_NO_THROW(control::make_controller(every_row_problem(), m));
  auto obstacles = test::thesis_4_5_problem();
  obstacles.obstacles.obstacles.push_back({"ball", geometry::Sphere{Eigen::Vector3d(0.9, -0.2, 0.4), 0.05}});
  obstacles.obstacles.bodies.push_back({"tool", obstacles.tip, obstacles.tip, 0.02});
  ASSERT_TRUE(obstacles.obstacles.constrains());
  EXPECT_NO_THROW(control::make_controller(obstacles, m));
  control::HorizonProblem nlp(obstacles, m.sqp);
  EXPECT_EQ(nlp.inequalities(), 5);
}

}  // namespace
}  // namespace holotrack
