// Reading a study file: what it yields, and each error naming the file, the line and the key.
#include <gtest/gtest.h>

#include <filesystem>

#include "holotrack/error.hpp"
#include "holotrack/io/study_file.hpp"
#include "support/cli_process.hpp"

namespace holotrack::io {
namespace {

const std::string kScenario = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml";

TEST(StudyFile, ReadsTheGridSeedsAndDistributions) {
  test::TempDirectory dir;
  const auto study = load_study(dir.write("s.yaml", "scenario: " + kScenario + R"(
method: sqp_recommended
alpha: 0:0.1:1
variants:
  - name: n5
  - name: n1
    set: [methods.sqp_recommended.horizon=1]
seeds: 50
chunk_runs: 16
plant:
  latency_s: {uniform: [0, 0.02]}
  bandwidth_hz: 12
)"));
  EXPECT_EQ(study.alpha.size(), 11u);
  EXPECT_DOUBLE_EQ(study.alpha[9], 0.9);
  EXPECT_EQ(study.points(), 22u);
  EXPECT_EQ(study.runs(), 1100u);
  EXPECT_EQ(study.chunks(), 69u);  // ceil(1100 / 16)
  ASSERT_EQ(study.scenarios.size(), 2u);
  EXPECT_EQ(study.scenarios[0].methods[study.method_index[0]].sqp.horizon, 5);
  EXPECT_EQ(study.scenarios[1].methods[study.method_index[1]].sqp.horizon, 1);
  EXPECT_EQ(study.variants[study.variant_of(12)].name, "n1");
  EXPECT_DOUBLE_EQ(study.alpha_of(12), 0.1);
  ASSERT_TRUE(study.plant.latency_s.has_value());
  EXPECT_EQ(study.plant.latency_s->kind, analysis::Distribution::Kind::Uniform);
  EXPECT_EQ(study.plant.bandwidth_hz->a, 12.0);
}

// The error's location and message of a study whose body (after the scenario line) is `body`.
Error error_of(const std::string& body) {
  test::TempDirectory dir;
  const std::string path = dir.write("bad.yaml", "scenario: " + kScenario + "\n" + body);
  try {
    load_study(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, path);
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << body;
  return Error({}, "");
}

TEST(StudyFile, ErrorsNameFileLineAndKey) {
  struct Case {
    std::string body, key, message;
    int line;
  };
  const std::vector<Case> cases{
      {"method: sqp_a090\nseeds: 4\nsead: 3\n", "sead", "seed", 4},
      {"method: sqp_a090\nseeds: 1\n", "seeds", "expected", 3},
      {"method: sqp_a090\nseeds: 4\nalpha: 0:0.5:2\n", "alpha", "[0, 1]", 4},
      {"method: sqp_a090\nseeds: 4\nalpha: 0:x:1\n", "alpha", "expected", 4},
      {"method: nope\nseeds: 4\n", "method", "nope", 2},
      {"method: kc_kb5_kr10\nseeds: 4\nalpha: [0.5]\n", "method", "sqp block", 2},
      {"method: sqp_a090\nseeds: 4\nplant:\n  latency_s: {uniform: [0.02, 0.01]}\n", "plant.latency_s.uniform",
       "lo <= hi", 5},
      {"method: sqp_a090\nseeds: 4\nplant:\n  latency_s: {gauss: [0, 1]}\n", "plant.latency_s.gauss", "uniform, normal",
       5},
      {"method: sqp_a090\nseeds: 4\nplant:\n  bandwidth_hz: 0\n", "plant.bandwidth_hz", "> 0 Hz", 5},
      {"method: sqp_a090\nseeds: 4\nset: [plant.type=ideal]\nplant:\n  latency_s: 0.01\n", "plant", "ideal", 5},
      {"method: sqp_a090\nseeds: 4\nvariants:\n  - name: a\n    set: [nokey]\n", "variants.a.set[1]", "key=value", 6},
  };
  for (const auto& c : cases) {
    const Error e = error_of(c.body);
    EXPECT_EQ(e.where().key, c.key) << c.body << " -> " << e.what();
    EXPECT_EQ(e.where().line, c.line) << c.body << " -> " << e.what();
    EXPECT_NE(e.message().find(c.message), std::string::npos) << c.body << " -> " << e.what();
  }
}

TEST(StudyFile, EveryExampleStudyLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(HOLOTRACK_SOURCE_DIR) + "/examples/study")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ++count;
    const auto study = load_study(entry.path().string());
    EXPECT_GE(study.runs(), 2u);
    EXPECT_EQ(study.scenarios.size(), study.variants.size());
  }
  EXPECT_GE(count, 1);
}

TEST(StudyFile, AMissingScenarioIsNamed) {
  test::TempDirectory dir;
  const std::string path = dir.write("s.yaml", "scenario: nowhere.yaml\nmethod: sqp\nseeds: 3\n");
  try {
    load_study(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "scenario");
    EXPECT_EQ(e.where().line, 1);
    EXPECT_NE(e.message().find("nowhere.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace holotrack::io
