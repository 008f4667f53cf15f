// Overrides (holotrack --set key=value) change the document before it is read, and bad ones name themselves.
#include <gtest/gtest.h>

#include <numbers>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

using Overrides = std::vector<std::pair<std::string, std::string>>;

io::Scenario load_with(const Overrides& overrides, const std::string& text = test::base_scenario()) {
  test::TempFolder dir;
  return io::load_scenario(dir.write("s.yaml", text), overrides);
}

Error error_of(const Overrides& overrides, const std::string& text = test::base_scenario()) {
  test::TempFolder dir;
  try {
    io::load_scenario(dir.write("s.yaml", text), overrides);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "loaded without error";
  return Error({}, "none");
}

TEST(ScenarioOverrides, SetValuesByKeyIndexAndName) {
  const auto s = load_with({{"task.period_s", "0.012"},
                            {"methods.0.k_b", "7"},        // index, counted from 0
                            {"methods.sqp.alpha", "0.3"},  // by name
                            {"plant.type", "kinematic"},   // a block the file lacks
                            {"plant.latency_s", "0.024"},
                            {"task.constraints.elbow_plane.offset_mm", "[25, 0, 0]"}});  // replaces offset_m
  EXPECT_EQ(s.problem.period_s, 0.012);
  ASSERT_EQ(s.methods.size(), 2u);
  EXPECT_EQ(s.methods[0].kc.k_b, 7.0);
  EXPECT_EQ(s.methods[1].sqp.alpha, 0.3);
  EXPECT_EQ(s.plant.kind, io::PlantKind::Kinematic);
  EXPECT_EQ(s.plant.latency_s, 0.024);
  // offset 25 mm along x of F4 (right_lower_elbow is F4 itself, no fixed transform).
  EXPECT_NEAR(s.problem.constraints.at(0).point.offset_in_frame_m.x(), 0.025, 1e-17);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();  // 0.024 s is 2 periods of 0.012 s
}

TEST(ScenarioOverrides, UnitSpellingReplacesTheOther) {
  const auto s = load_with({{"start.q_deg", "[0, -30, 90, 45, -60, 45, 0]"}});
  using std::numbers::pi;
  EXPECT_NEAR(s.start_q[0], 0.0, 0.0);
  EXPECT_NEAR(s.start_q[2], pi / 2, 1e-15);  // 90 deg
  EXPECT_NEAR(s.start_q[1], -pi / 6, 1e-15);
}

TEST(ScenarioOverrides, LaterOverridesWin) {
  const auto s = load_with({{"task.period_s", "0.1"}, {"task.period_s", "0.02"}});
  EXPECT_EQ(s.problem.period_s, 0.02);
}

TEST(ScenarioOverrides, UnknownKeysNameTheOverride) {
  const Error e = error_of({{"task.perod_s", "1"}});
  EXPECT_EQ(e.where().key, "task.perod_s");
  EXPECT_EQ(e.where().line, 0);  // the key is not in the file
  EXPECT_NE(e.message().find("did you mean 'period_s'"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("override 'task.perod_s=1'"), std::string::npos) << e.what();

  const Error top = error_of({{"plnt.type", "kinematic"}});
  EXPECT_EQ(top.where().key, "plnt");
  EXPECT_NE(top.message().find("override 'plnt.type=kinematic'"), std::string::npos) << top.what();
}

TEST(ScenarioOverrides, BadValuesKeepTheFileLineAndNameTheOverride) {
  const std::string text = test::base_scenario();
  const Error e = error_of({{"task.period_s", "-1"}}, text);
  EXPECT_EQ(e.where().key, "task.period_s");
  EXPECT_EQ(e.where().line, test::line_of(text, "period_s"));
  EXPECT_NE(e.message().find("T > 0"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("override 'task.period_s=-1'"), std::string::npos) << e.what();

  const Error v = error_of({{"start.q_rad", "[0, 0, 0]"}}, text);
  EXPECT_EQ(v.where().key, "start.q_rad");
  EXPECT_NE(v.message().find("expected 7 values, got 3"), std::string::npos) << v.what();
  // An element inside an override's value has no file line.
  const Error n = error_of({{"start.q_rad", "[0, 0, x, 0, 0, 0, 0]"}}, text);
  EXPECT_EQ(n.where().key, "start.q_rad[3]");
  EXPECT_EQ(n.where().line, 0);
  EXPECT_NE(n.message().find("override 'start.q_rad=[0, 0, x, 0, 0, 0, 0]'"), std::string::npos) << n.what();
}

TEST(ScenarioOverrides, BadPathsFail) {
  const Error index = error_of({{"methods.7.alpha", "0.3"}});
  EXPECT_EQ(index.where().key, "methods.7.alpha");
  EXPECT_NE(index.message().find("out of range"), std::string::npos) << index.what();

  const Error name = error_of({{"methods.lqr.alpha", "0.3"}});
  EXPECT_NE(name.message().find("no item named 'lqr'"), std::string::npos) << name.what();
  EXPECT_NE(name.message().find("items: kc, sqp"), std::string::npos) << name.what();

  const Error scalar = error_of({{"task.period_s.x", "1"}});
  EXPECT_NE(scalar.message().find("single value"), std::string::npos) << scalar.what();

  const Error empty = error_of({{"task..period_s", "1"}});
  EXPECT_NE(empty.message().find("empty segment"), std::string::npos) << empty.what();

  const Error yaml = error_of({{"task.period_s", "[1,"}});
  EXPECT_NE(yaml.message().find("not valid YAML"), std::string::npos) << yaml.what();
}

TEST(ScenarioOverrides, ParseOverride) {
  EXPECT_EQ(io::parse_override("task.period_s=0.012"), (std::pair<std::string, std::string>{"task.period_s", "0.012"}));
  EXPECT_EQ(io::parse_override("a.b=c=d").second, "c=d");  // the first '=' splits
  EXPECT_EQ(io::parse_override("a.b=").second, "");
  EXPECT_THROW(io::parse_override("task.period_s"), Error);
  EXPECT_THROW(io::parse_override("=3"), Error);
}

}  // namespace
}  // namespace holotrack
