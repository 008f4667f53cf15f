// examples/obstacle.yaml end to end: with the QP's velocity dampers, and with the SQP's distance inequalities (both
// backends), no body comes closer to an obstacle than d_s (less a tolerance); without them (obstacles.enforce: false)
// the same path goes through the ball and the table, so the test can fail. The logged distances are checked against
// FCL at the logged angles.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/error.hpp"
#include "holotrack/geometry/fcl_distance.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

const std::string kExample = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/obstacle.yaml";

sim::Log run_qp(const io::Scenario& s) { return sim::run(s, s.methods.front(), sim::default_controller_factory()); }

TEST(ObstacleExample, DampersKeepTheMinimumDistance) {
  const io::Scenario s = io::load_scenario(kExample);
  ASSERT_EQ(s.problem.obstacles.pairs(), 4);
  const sim::Log log = run_qp(s);
  ASSERT_EQ(log.distance_m.rows(), 4);
  const analysis::Metrics m = analysis::compute_metrics(log);
  std::printf("[ measured ] with dampers: min distance %.6g m (d_s = %g m), max |e_p| %.3g m, %d infeasible rows\n",
              m.obstacles.min_over_pairs_m, s.problem.obstacles.min_distance_m, m.max_abs_error_m,
              m.count(control::StepStatus::Infeasible));
  // The damper holds d' >= -xi (d - d_s)/(d_i - d_s) for the velocity at the start of each period; over the period
  // d changes by that rate plus T^2/2 d'' (d'' ~ |u|^2 |kinematic Hessian| ~ 0.1 m/s^2 here): at most ~1e-4 m
  // below d_s. Measured: 10.001 mm, i.e. above d_s.
  EXPECT_GE(m.obstacles.min_over_pairs_m, s.problem.obstacles.min_distance_m - 1e-4);
  EXPECT_EQ(m.obstacles.rows_below_required, 0);
  EXPECT_EQ(m.count(control::StepStatus::Fallback), 0);
  // The obstacles do stand in the way: the tip leaves the path where the path enters the keep-out zone.
  EXPECT_GT(m.max_abs_error_m, 0.01);
  EXPECT_LT(m.max_abs_error_m, 0.05);
}

TEST(ObstacleExample, WithoutTheConstraintThePathCollides) {
  const io::Scenario s = io::load_scenario(kExample, {{"obstacles.enforce", "false"}});
  const sim::Log log = run_qp(s);
  const analysis::Metrics m = analysis::compute_metrics(log);
  std::printf("[ measured ] without: min distance %.6g m, max |e_p| %.3g m\n", m.obstacles.min_over_pairs_m,
              m.max_abs_error_m);
  EXPECT_LT(m.obstacles.min_over_pairs_m, 0.0);  // penetration: -32 mm measured
  EXPECT_GT(m.obstacles.rows_below_required, 0);
  EXPECT_LT(m.max_abs_error_m, 1e-4);  // and the path itself is tracked
}

TEST(ObstacleExample, LoggedDistancesAgreeWithFcl) {
  const io::Scenario s = io::load_scenario(kExample);
  const sim::Log log = run_qp(s);
  const auto& set = s.problem.obstacles;
  kinematics::Workspace ws(*s.problem.robot);
  int compared = 0;
  for (int r = 0; r < log.rows(); r += 10) {
    kinematics::compute_forward(*s.problem.robot, log.theta_rad.col(r), ws);
    for (int k = 0; k < set.pairs(); ++k) {
      const auto& body = set.bodies[static_cast<std::size_t>(k) / set.obstacles.size()];
      const auto& obstacle = set.obstacles[static_cast<std::size_t>(k) % set.obstacles.size()];
      const double fcl =
          geometry::fcl_body_distance(kinematics::point_position_m(ws, body.from),
                                      kinematics::point_position_m(ws, body.to), body.radius_m, obstacle.shape);
      EXPECT_NEAR(log.distance_m(k, r), fcl, 1e-6)
          << log.distance_names[static_cast<std::size_t>(k)] << " row " << r;  // as in tests/geometry
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(ObstacleExample, KcRefusesEnforcedDistancesWithItsReason) {
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"{name: m, type: kc}", "expected qp or sqp with obstacles: kc has no inequality constraints"}};
  for (const auto& [method, reason] : refused) {
    try {
      io::load_scenario(kExample, {{"methods", "[" + method + "]"}});
      ADD_FAILURE() << method;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
  // sqp with one period is accepted with both backends, and so are the receding horizon and the other objectives.
  for (const std::string backend : {"own", "nlopt_slsqp"})
    EXPECT_NO_THROW(io::load_scenario(kExample, {{"methods", "[{name: m, type: sqp, backend: " + backend + "}]"}}))
        << backend;
  EXPECT_NO_THROW(io::load_scenario(kExample, {{"methods", "[{name: m, type: sqp, horizon: 5}]"}}));
  // Monitoring only: every method runs and logs the distances.
  const io::Scenario s =
      io::load_scenario(kExample, {{"obstacles.enforce", "false"}, {"methods", "[{name: m, type: kc}]"}});
  EXPECT_EQ(run_qp(s).distance_m.rows(), 4);
}

// SQP with the nonlinear inequalities d_k(theta + uT) >= d_s (NLopt SLSQP backend): met at the end of each period,
// which in the ideal plant is the next sample, to the solver's tolerance.
TEST(ObstacleExample, SqpKeepsTheDistanceAtTheEndOfEachPeriod) {
  const io::Scenario s =
      io::load_scenario(kExample, {{"methods",
                                    "[{name: sqp, type: sqp, backend: nlopt_slsqp, alpha: 0.5, epsilon_radps: 0.5, "
                                    "smoothing_weight: 0.1, tolerance: 1e-8}]"}});
  const sim::Log log = run_qp(s);
  const analysis::Metrics m = analysis::compute_metrics(log);
  std::printf(
      "[ measured ] sqp (nlopt): min distance %.8g m, max |e_p| %.3g m, statuses solved %d infeasible %d other %d\n",
      m.obstacles.min_over_pairs_m, m.max_abs_error_m, m.count(control::StepStatus::Solved),
      m.count(control::StepStatus::Infeasible),
      log.rows() - m.count(control::StepStatus::Solved) - m.count(control::StepStatus::Infeasible));
  // NLopt meets h >= 0 to its tolerance (1e-8 m here); 1e-6 m leaves room for steps that end Infeasible at a
  // point the solver reports as its best.
  EXPECT_GE(m.obstacles.min_over_pairs_m, s.problem.obstacles.min_distance_m - 1e-6);
  EXPECT_GT(m.max_abs_error_m, 0.01);  // the obstacles are in the way
}

// The outcomes both SQPs share on the example: no logged distance below d_s by more than 1e-6 m (why: at each test),
// no Fallback, the obstacles in the way of the path, and the tracking error within 1 mm of a reference run's.
void expect_keeps_the_distance(const char* label, const io::Scenario& s, const analysis::Metrics& m,
                               const analysis::Metrics& reference) {
  std::printf(
      "[ measured ] %s: min distance %.8g m, max |e_p| %.5g m (reference %.5g m), solved %d infeasible %d fallback "
      "%d\n",
      label, m.obstacles.min_over_pairs_m, m.max_abs_error_m, reference.max_abs_error_m,
      m.count(control::StepStatus::Solved), m.count(control::StepStatus::Infeasible),
      m.count(control::StepStatus::Fallback));
  EXPECT_GE(m.obstacles.min_over_pairs_m, s.problem.obstacles.min_distance_m - 1e-6);
  EXPECT_EQ(m.count(control::StepStatus::Fallback), 0);
  EXPECT_GT(m.max_abs_error_m, 0.01);  // the obstacles are in the way
  EXPECT_NEAR(m.max_abs_error_m, reference.max_abs_error_m, 1e-3);
}

// The same program with holotrack's own SQP (the default backend): d_k(theta + uT) >= d_s is a hard inequality of every
// step, the elastic one included, and in the ideal plant theta + uT is the next sample, so no logged distance is below
// d_s by more than the solver's tolerance (1e-8 m here; 1e-6 m as for NLopt). Both backends solve the same program:
// their tracking errors agree (28.76 and 28.84 mm measured; 1 mm allowed for different local optima of the steps
// where the path is blocked).
TEST(ObstacleExample, OwnSqpKeepsTheDistanceAtTheEndOfEachPeriod) {
  const std::string settings = "alpha: 0.5, epsilon_radps: 0.5, smoothing_weight: 0.1, tolerance: 1e-8";
  const io::Scenario s = io::load_scenario(kExample, {{"methods", "[{name: sqp, type: sqp, " + settings + "}]"}});
  ASSERT_EQ(s.methods.front().sqp.backend, control::SqpBackend::Own);
  const analysis::Metrics m = analysis::compute_metrics(run_qp(s));
  const io::Scenario ref =
      io::load_scenario(kExample, {{"methods", "[{name: sqp, type: sqp, backend: nlopt_slsqp, " + settings + "}]"}});
  const analysis::Metrics m_ref = analysis::compute_metrics(run_qp(ref));
  expect_keeps_the_distance("sqp (own), reference nlopt", s, m, m_ref);
}

// The receding-horizon SQP keeps d(theta_k+1) >= d_s at every stage of its plan; the first stage is the one-step
// program's inequality, and in the ideal plant theta_1 = theta + u_0 T is the next sample, so no logged distance is
// below d_s by more than the solver's tolerance (1e-8 m), except after steps that run out of iterations in the elastic
// mode and return their best point (measured: 1e-9 m below at N = 5, 2.3e-8 m at N = 10); 1e-6 m as for the one-step
// SQP. Where the path is blocked the tracking error is the obstacles' (28.84 mm at N = 5 and 10,
// 28.76 mm one step ahead, measured): 1 mm allowed, as between the two one-step backends.
TEST(ObstacleExample, HorizonSqpKeepsTheDistanceAtEveryStage) {
  const std::string settings = "alpha: 0.5, epsilon_radps: 0.5, smoothing_weight: 0.1, tolerance: 1e-8";
  const io::Scenario one = io::load_scenario(kExample, {{"methods", "[{name: sqp, type: sqp, " + settings + "}]"}});
  const analysis::Metrics m_one = analysis::compute_metrics(run_qp(one));
  for (const int N : {5, 10}) {
    SCOPED_TRACE(N);
    // horizon_metric 0.01 as in the example's block (examples/obstacle.yaml says why).
    const io::Scenario s =
        io::load_scenario(kExample, {{"methods", "[{name: h, type: sqp, horizon: " + std::to_string(N) +
                                                     ", horizon_metric: 0.01, " + settings + "}]"}});
    ASSERT_EQ(s.methods.front().sqp.horizon, N);
    const analysis::Metrics m = analysis::compute_metrics(run_qp(s));
    expect_keeps_the_distance(N == 5 ? "sqp horizon 5, reference one step" : "sqp horizon 10, reference one step", s, m,
                              m_one);
  }
}

// The counter-check: the same own SQP without the inequalities (obstacles.enforce: false) tracks the path through the
// ball and the table.
TEST(ObstacleExample, OwnSqpWithoutTheConstraintPenetrates) {
  const io::Scenario s = io::load_scenario(
      kExample, {{"obstacles.enforce", "false"},
                 {"methods",
                  "[{name: sqp, type: sqp, alpha: 0.5, epsilon_radps: 0.5, smoothing_weight: 0.1, tolerance: 1e-8}]"}});
  const analysis::Metrics m = analysis::compute_metrics(run_qp(s));
  std::printf("[ measured ] sqp (own) without: min distance %.6g m, max |e_p| %.3g m\n", m.obstacles.min_over_pairs_m,
              m.max_abs_error_m);
  EXPECT_LT(m.obstacles.min_over_pairs_m, 0.0);
  EXPECT_LT(m.max_abs_error_m, 1e-4);
}

}  // namespace
}  // namespace holotrack
