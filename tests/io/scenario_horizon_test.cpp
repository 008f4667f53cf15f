// The SQP's horizon and objective keys (docs/scenario.md): read into SqpSettings, and every bad value refused with
// one holotrack::Error naming the file, the line and the dotted key.
#include <gtest/gtest.h>

#include <random>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "scenario_files.hpp"
#include "support/kdl_oracle.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using test::base_scenario;
using test::line_of;
using test::replace;

const std::string kAlpha = "    alpha: 0.9\n";

io::Scenario load(const std::string& text) { return test::load_text(text); }

void expect_error(const char* name, const std::string& text, const std::string& key, const std::string& needle,
                  const std::string& part) {
  SCOPED_TRACE(name);
  test::expect_load_error(text, key, needle, part);
}

TEST(ScenarioHorizon, ReadsHorizonAndObjectiveWeights) {
  const auto s = load(
      replace(base_scenario(), kAlpha,
              kAlpha + "    horizon: 10\n    horizon_metric: 0.01\n    objective: {velocity_norm: 0.5, thesis: 2}\n"));
  const auto& sqp = s.methods.back().sqp;
  EXPECT_EQ(sqp.horizon, 10);
  EXPECT_EQ(sqp.horizon_metric, 0.01);
  EXPECT_EQ(sqp.objective.thesis, 2.0);
  EXPECT_EQ(sqp.objective.velocity_norm, 0.5);
  EXPECT_EQ(sqp.objective.tip_manipulability, 0.0);  // a term not named has weight 0
  EXPECT_EQ(sqp.objective.joint_limit_distance, 0.0);
  // Without the keys: the one-step eq 3.83.
  const auto d = load(base_scenario());
  EXPECT_EQ(d.methods.back().sqp.horizon, 1);
  EXPECT_TRUE(d.methods.back().sqp.objective.is_thesis());
}

TEST(ScenarioHorizon, RefusesBadValues) {
  const std::string b = base_scenario();
  expect_error("horizon 0", replace(b, kAlpha, kAlpha + "    horizon: 0\n"), "methods.sqp.horizon", "horizon: 0",
               "[1, 50]");
  expect_error("horizon 2.5", replace(b, kAlpha, kAlpha + "    horizon: 2.5\n"), "methods.sqp.horizon", "horizon: 2.5",
               "integer");
  expect_error("unknown term", replace(b, kAlpha, kAlpha + "    objective:\n      speed: 1\n"),
               "methods.sqp.objective.speed", "speed: 1", "unknown key 'speed'");
  expect_error("negative weight", replace(b, kAlpha, kAlpha + "    objective:\n      velocity_norm: -1\n"),
               "methods.sqp.objective.velocity_norm", "velocity_norm: -1", "weight >= 0");
  expect_error("objective not a mapping", replace(b, kAlpha, kAlpha + "    objective: 3\n"), "methods.sqp.objective",
               "objective: 3", "mapping");
  expect_error("metric 0", replace(b, kAlpha, kAlpha + "    horizon_metric: 0\n"), "methods.sqp.horizon_metric",
               "horizon_metric: 0", "metric > 0");
}

// A program of more than control::kAllocationFreeVariables (N x dof) variables is kept, with a warning at its
// horizon key that its steps may allocate; Baxter at the longest horizon (50 x 7 = 350) gets none.
TEST(ScenarioHorizon, WarnsWhenAProgramIsTooLargeToRunAllocationFree) {
  const auto baxter = load(replace(base_scenario(), kAlpha, kAlpha + "    horizon: 50\n"));
  for (const auto& w : baxter.warnings) EXPECT_EQ(w.find("allocate"), std::string::npos) << w;

  test::TempFolder folder;
  std::mt19937 rng(11);
  const std::string urdf = folder.write("chain.urdf", test::urdf_from_robot(test::random_chain(rng, 11, 0.0)));
  auto scenario = [&](int horizon) {
    return "name: chain\nmodel:\n  urdf: " + urdf +
           "\n  base_link: link0\n  tip_link: tool\n"
           "start:\n  q_rad: [0.3, 0.4, 0.5, 0.3, 0.4, 0.5, 0.3, 0.4, 0.5, 0.3, 0.4]\n"
           "task:\n  period_s: 0.05\n  duration_s: 1\n  position_only: true\n  trajectory:\n    type: thesis_4_9\n"
           "methods:\n  - name: long\n    type: sqp\n    horizon: " +
           std::to_string(horizon) + "\n";
  };
  const auto fits = test::load_text(scenario(46));  // 506 variables
  for (const auto& w : fits.warnings) EXPECT_EQ(w.find("allocate"), std::string::npos) << w;
  const auto large = test::load_text(scenario(47));  // 517
  ASSERT_EQ(large.warnings.size(), 1u);
  EXPECT_NE(large.warnings[0].find("methods.long.horizon: N x dof = 517 variables, more than the 512"),
            std::string::npos)
      << large.warnings[0];
  EXPECT_EQ(large.methods.back().sqp.horizon, 47);  // the block is kept
}

}  // namespace
}  // namespace holotrack
