// KC with the thesis' curve-fitted gradients (`gradients: thesis_fit`, eqs 4.11-4.12) against its exact gradients on
// the 4.5 study (kinematic plant, 40 s), to test the thesis' claim that W_b rises from 5.6e-3 to 6.5e-3 as k_b goes
// from 0 to 1000 (Figure 4.21). Measured: with eq 3.13 as printed the k_b term is zero with either gradient (null(J_b)
// is joint 4's direction, and neither gradient has a theta_4 entry), so W_b does not move with k_b; pushed through the
// task's null space (`wb_push: task_null_space`) W_b rises from 5.67e-3 to 6.51e-3 (fit) or 6.53e-3 (exact).
#include <gtest/gtest.h>

#include <string>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

std::string thesis_file(const std::string& name) {
  return std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/" + name + ".yaml";
}

analysis::Metrics kc_run(const std::string& gradients, const std::string& push, double k_b, double k_r) {
  const std::string block = "[{name: kc, type: kc, kp_per_s: [2.5, 3.0, 3.75], gradients: " + gradients +
                            ", wb_push: " + push + ", k_b: " + std::to_string(k_b) + ", k_r: " + std::to_string(k_r) +
                            "}]";
  const io::Scenario s = io::load_scenario(thesis_file("scleronomic_experiment"), {{"methods", block}});
  return analysis::compute_metrics(sim::run(s, s.methods.front(), sim::default_controller_factory()));
}

TEST(ThesisFitKc, Eq313AsPrintedDoesNotMoveWbWithKbWithEitherGradient) {
  for (const std::string gradients : {"exact", "thesis_fit"}) {
    SCOPED_TRACE(gradients);
    const auto low = kc_run(gradients, "joint_space", 0.0, 10.0), high = kc_run(gradients, "joint_space", 1000.0, 10.0);
    // The same runs to rounding: the k_b term is a projection onto span(e_4) of a gradient with no theta_4 entry.
    EXPECT_NEAR(high.W_b, low.W_b, 1e-9 * low.W_b);
    EXPECT_NEAR(high.W_r, low.W_r, 1e-9 * low.W_r);
  }
}

TEST(ThesisFitKc, ThroughTheTaskNullSpaceWbRisesWithKbAsTheThesisReports) {
  for (const std::string gradients : {"exact", "thesis_fit"}) {
    SCOPED_TRACE(gradients);
    const auto low = kc_run(gradients, "task_null_space", 0.0, 0.0),
               high = kc_run(gradients, "task_null_space", 1000.0, 0.0);
    EXPECT_GT(high.W_b, 1.1 * low.W_b);
    // The thesis' range, 5.6e-3 to 6.5e-3 (Figure 4.21), at both ends within 5 %.
    EXPECT_NEAR(low.W_b, 5.6e-3, 0.05 * 5.6e-3);
    EXPECT_NEAR(high.W_b, 6.5e-3, 0.05 * 6.5e-3);
    EXPECT_EQ(high.count(control::StepStatus::Solved), high.rows);
  }
}

TEST(ThesisFitKc, TheFitsChangeWhatKcClimbsAndAreRefusedOffTheThesisArm) {
  // k_r = 10: the fitted w_r gradient, whose theta_5 slope has the index's opposite sign near the start
  // (tests/manipulability/thesis_fits_test.cpp), climbs elsewhere: W_r 4.57 against 6.71 (measured).
  const auto exact = kc_run("exact", "joint_space", 5.0, 10.0), fit = kc_run("thesis_fit", "joint_space", 5.0, 10.0);
  EXPECT_GT(exact.W_r - fit.W_r, 1.0);
  try {
    io::load_scenario(thesis_file("preliminary"), {{"methods", "[{name: kc, type: kc, gradients: thesis_fit}]"}});
    FAIL() << "expected an error: the fits hold for the thesis' constraint only";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gradients"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holotrack
