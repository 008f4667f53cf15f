// The manipulability-index objective keys of the SQP (docs/scenario.md, "objective"): weights, failed_joints (joint
// names) and avoidance_point read into SqpObjectiveWeights, and every bad value refused with one holotrack::Error
// naming the file, the line and the dotted key.
#include <gtest/gtest.h>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "scenario_files.hpp"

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

std::string with_objective(const std::string& lines) {
  return replace(base_scenario(), kAlpha, kAlpha + "    objective:\n" + lines);
}

TEST(ScenarioIndexObjectives, ReadsWeightsAndParameters) {
  const auto s = load(with_objective(
      "      min_semi_axis: 1\n      inverse_condition: 2\n      polytope_volume: 0.01\n      extended_manipulability: "
      "3\n"
      "      null_space_manipulability: 4\n      failed_joints: [right_w0, right_s0]\n      avoidance: 5\n"
      "      avoidance_point: {link: right_lower_elbow, offset_mm: [50, 0, 0]}\n"));
  const auto& w = s.methods.back().sqp.objective;
  EXPECT_EQ(w.thesis, 0.0);  // not named
  EXPECT_EQ(w.min_semi_axis, 1.0);
  EXPECT_EQ(w.inverse_condition, 2.0);
  EXPECT_EQ(w.polytope_volume, 0.01);
  EXPECT_EQ(w.extended_manipulability, 3.0);
  EXPECT_EQ(w.null_space_manipulability, 4.0);
  EXPECT_EQ(w.failed_joints, (std::vector<int>{4, 0}));
  EXPECT_EQ(w.avoidance, 5.0);
  EXPECT_EQ(w.avoidance_link, "right_lower_elbow");
  EXPECT_NEAR(w.avoidance_offset_m.x(), 0.05, 1e-15);
  EXPECT_FALSE(w.is_thesis());
}

TEST(ScenarioIndexObjectives, RefusesBadValues) {
  expect_error("negative weight", with_objective("      polytope_volume: -1\n"),
               "methods.sqp.objective.polytope_volume", "polytope_volume: -1", ">= 0");
  expect_error("no failed joints", with_objective("      null_space_manipulability: 1\n"), "methods.sqp.objective",
               "objective:", "failed_joints");
  expect_error("unknown joint",
               with_objective("      null_space_manipulability: 1\n      failed_joints: [right_w0, elbow]\n"),
               "methods.sqp.objective.failed_joints[2]", "failed_joints:", "right_s0, right_s1");
  expect_error("twice",
               with_objective("      null_space_manipulability: 1\n      failed_joints: [right_w0, right_w0]\n"),
               "methods.sqp.objective.failed_joints[2]", "failed_joints:", "twice");
  expect_error("too many",
               with_objective("      null_space_manipulability: 1\n      failed_joints: [right_s0, right_s1, right_e0, "
                              "right_e1, right_w0]\n"),
               "methods.sqp.objective.failed_joints", "failed_joints:", "at most 4");
  expect_error("failed joints without the term", with_objective("      thesis: 1\n      failed_joints: [right_w0]\n"),
               "methods.sqp.objective.failed_joints", "failed_joints:", "only with null_space_manipulability");
  expect_error("no avoidance point", with_objective("      avoidance: 1\n"), "methods.sqp.objective",
               "objective:", "avoidance_point");
  expect_error("unknown link", with_objective("      avoidance: 1\n      avoidance_point:\n        link: elbow\n"),
               "methods.sqp.objective.avoidance_point.link", "link: elbow", "elbow");
  expect_error("unknown point key",
               with_objective("      avoidance: 1\n      avoidance_point: {link: right_lower_elbow, offset: 1}\n"),
               "methods.sqp.objective.avoidance_point.offset", "avoidance_point:", "unknown key 'offset'");
}

}  // namespace
}  // namespace holotrack
