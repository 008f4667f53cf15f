// The tracking problem's rules (task::constraint_problem, shaft_problem, TrackingProblem::first_problem) report the
// field path of the value they refuse; the scenario reader fails at the YAML node it read that value from. Each
// case writes a small scenario with one bad value and checks the file, the line the test wrote it on, the dotted
// key and the rule's expected-what text.
#include <gtest/gtest.h>

#include "scenario_files.hpp"

namespace holotrack {
namespace {

using test::base_scenario;
using test::replace;

const std::string kRows = "      rows: [[1, 0, 0, 0, 0, 0]]\n";
const std::string kElbow =
    "  constraints:\n    - name: elbow_plane\n      link: right_lower_elbow\n      offset_m: [0.05, 0, 0]\n" + kRows;

// A row with a displacement and a rotation part (unit, so the unit-row rule passes): refused at that row.
TEST(ScenarioProblemRules, AMixedRowIsRefusedAtItsRow) {
  test::expect_load_error(replace(base_scenario(), kRows, "      rows: [[1, 0, 0, 0, 0, 0], [0, 0.6, 0, 0.8, 0, 0]]\n"),
                          "task.constraints.elbow_plane.rows[2]", "rows:", "either a displacement");
}

// Six independent rows on frame 7 of the full-pose task keep m < b and m < n, but fix every direction (m < 6).
TEST(ScenarioProblemRules, SixRowsAreRefusedAtTheRows) {
  std::string s = replace(base_scenario(), "  position_only: true\n", "  position_only: false\n");
  s = replace(s, "link: right_lower_elbow", "frame: 7");
  s = replace(s, kRows,
              "      rows: [[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0],\n"
              "             [0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 1]]\n");
  test::expect_load_error(s, "task.constraints.elbow_plane.rows", "rows:", "expected m < 6 rows");
}

// A row on frame 2 and two rows on frame 3: each has m < b, but frames 1..3 carry 3 rows for b = 3 joints.
TEST(ScenarioProblemRules, RowsUpToALinkAreCountedAtTheConstraintList) {
  const std::string two =
      "  constraints:\n    - {name: a, frame: 2, rows: [[1, 0, 0, 0, 0, 0]]}\n"
      "    - {name: b, frame: 3, rows: [[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0]]}\n";
  test::expect_load_error(replace(base_scenario(), kElbow, two), "task.constraints",
                          "constraints:", "expected fewer constraint rows on frames 1..3 than b = 3");
}

// 2 + 3 rows on frames 5 and 6 pass m < b everywhere; the remote centre's 2 rows make 7 for Baxter's 7 joints.
TEST(ScenarioProblemRules, RowsWithTheRemoteCentreAreCountedAgainstTheJoints) {
  const std::string rows =
      "  constraints:\n    - {name: a, frame: 5, rows: [[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0]]}\n"
      "    - {name: b, frame: 6, rows: [[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0]]}\n"
      "  remote_centre:\n    link: right_hand\n    shaft_start_m: [0, 0, 0]\n    shaft_end_m: [0, 0, 0.25]\n"
      "    trocar_along_shaft_m: 0.15\n";
  test::expect_load_error(replace(replace(base_scenario(), kElbow, rows), "    k_b: 5\n", ""), "task.constraints",
                          "constraints:", "got 7 for 7 (the remote centre counts 2)");
}

// A desired orientation in a position-only task: refused at task.orientation.
TEST(ScenarioProblemRules, AnOrientationInAPositionTaskIsRefusedAtIt) {
  test::expect_load_error(
      replace(base_scenario(), kElbow, kElbow + "  orientation: {type: constant, rpy_deg: [0, 0, 0]}\n"),
      "task.orientation", "orientation:", "expected position_only: false");
}

// The shaft's rules apply before the trocar is read: a 0.5 mm shaft is refused at shaft_end, not at the trocar's
// distance along it (which the short shaft would also refuse).
TEST(ScenarioProblemRules, AShortShaftIsRefusedAtItsEnd) {
  const std::string rcm =
      "  remote_centre:\n    frame: 7\n    shaft_start_m: [0, 0, 0]\n    shaft_end_mm: [0, 0, 0.5]\n"
      "    trocar_along_shaft_m: 0.15\n";
  test::expect_load_error(replace(replace(base_scenario(), kElbow, rcm), "    k_b: 5\n", ""),
                          "task.remote_centre.shaft_end_mm", "shaft_end_mm",
                          "expected a shaft at least 1 mm long, got 0.5 mm");
}

// The obstacles' scalars come from ObstacleSet's field table: each range is checked at the value's line, and the
// two-field rule d_i > d_s at the block (it names neither value alone).
TEST(ScenarioProblemRules, ObstacleSettingsAreCheckedAtTheirValues) {
  const std::string head = base_scenario() + "obstacles:\n";
  const std::string lists = "  shapes: [{name: ball, sphere: {center_m: [1, 0, 0], radius_m: 0.1}}]\n  bodies: []\n";
  test::expect_load_error(head + "  min_distance_mm: -5\n" + lists, "obstacles.min_distance_mm", "min_distance_mm",
                          "expected a distance >= 0, got -0.005");  // the SI value
  test::expect_load_error(head + "  damper_speed_mps: 0\n" + lists, "obstacles.damper_speed_mps", "damper_speed_mps",
                          "expected a speed > 0 m/s, got 0");
  test::expect_load_error(head + "  min_distance_m: 0.2\n" + lists, "obstacles",
                          "obstacles:", "expected influence_distance (0.1 m) above min_distance (0.2 m)");
  const auto s = test::load_text(head + "  min_distance_mm: 5\n  enforce: false\n" + lists);
  EXPECT_DOUBLE_EQ(s.problem.obstacles.min_distance_m, 5e-3);  // mm read as m (5 * 1e-3, to rounding)
  EXPECT_FALSE(s.problem.obstacles.enforce);
}

}  // namespace
}  // namespace holotrack
