// What the nodes load: a scenario's method by label or type, overrides, and errors that name the key.
#include <gtest/gtest.h>

#include "holotrack/error.hpp"
#include "holotrack_ros/node_setup.hpp"

namespace holotrack::ros_nodes {
namespace {

const std::string kScenario = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml";

TEST(NodeSetup, TakesTheNamedMethodOrTheFirst) {
  EXPECT_EQ(load_scenario_method(kScenario, "", "").method.label, "kc_kb5_kr10");
  const ScenarioMethod sqp = load_scenario_method(kScenario, "sqp_a090", "");
  EXPECT_EQ(sqp.method.label, "sqp_a090");
  EXPECT_EQ(sqp.problem.period_s, 0.05);
  EXPECT_EQ(load_scenario_method(kScenario, "sqp", "").method.label, "sqp_a089");
}

TEST(NodeSetup, AppliesOverrides) {
  const ScenarioMethod s = load_scenario_method(kScenario, "", "task.duration_s=5; plant.latency_s=0.02");
  EXPECT_EQ(s.scenario.duration_s, 5.0);
  EXPECT_EQ(s.scenario.plant.latency_s, 0.02);
  EXPECT_EQ(parse_overrides("").size(), 0u);
  EXPECT_EQ(parse_overrides("a=1;;b=[1, 2]").size(), 2u);
}

TEST(NodeSetup, ErrorsNameTheKey) {
  try {
    load_scenario_method(kScenario, "nope", "");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "~method");
    EXPECT_NE(e.message().find("kc_kb5_kr10"), std::string::npos) << e.message();
  }
  try {
    load_scenario_method("", "", "");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "~scenario");
  }
  EXPECT_THROW(load_scenario_method(kScenario, "", "task.duration_s"), Error);  // no '='
}

}  // namespace
}  // namespace holotrack::ros_nodes
