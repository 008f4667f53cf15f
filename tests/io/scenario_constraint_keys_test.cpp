// The task keys of the constraint features: constraint_feedback_per_s and remote_centre, read and refused with the
// file, line and key of the offending entry.
#include <gtest/gtest.h>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

using test::base_scenario;
using test::line_of;
using test::replace;

const std::string kRows = "      rows: [[1, 0, 0, 0, 0, 0]]\n";
const std::string kRcm =
    "  remote_centre:\n"
    "    link: right_hand\n"
    "    shaft_start_m: [0, 0, 0]\n"
    "    shaft_end_mm: [0, 0, 250]\n"
    "    trocar_along_shaft_m: 0.15\n";

// The scenario with the elbow constraint replaced by `task_extra`, and KC's k_b removed (KC with an RCM needs 0).
std::string rcm_scenario(const std::string& rcm = kRcm) {
  std::string s = base_scenario();
  s = replace(
      s,
      "  constraints:\n    - name: elbow_plane\n      link: right_lower_elbow\n      offset_m: [0.05, 0, 0]\n" + kRows,
      rcm);
  return replace(s, "    k_b: 5\n", "");
}

void expect_error(const std::string& text, const std::string& key, const std::string& needle, const std::string& part) {
  test::expect_load_error(text, key, needle, part);
}

TEST(ScenarioConstraintKeys, FeedbackGainDefaultsToAFifthOfThePeriodsRate) {
  test::TempFolder dir;
  const auto s = io::load_scenario(dir.write("a.yaml", base_scenario()));
  EXPECT_FALSE(s.problem.constraint_feedback_per_s.has_value());
  EXPECT_DOUBLE_EQ(s.problem.constraint_gain_per_s(), 0.2 / 0.05);
  const auto off = io::load_scenario(dir.write(
      "b.yaml", replace(base_scenario(), "  period_s: 0.05\n", "  period_s: 0.05\n  constraint_feedback_per_s: 0\n")));
  EXPECT_EQ(off.problem.constraint_gain_per_s(), 0.0);
  expect_error(replace(base_scenario(), "  period_s: 0.05\n", "  period_s: 0.05\n  constraint_feedback_per_s: -1\n"),
               "task.constraint_feedback_per_s", "constraint_feedback_per_s: -1",
               "expected a constraint feedback gain");
}

TEST(ScenarioConstraintKeys, RemoteCentreIsReadOnTheShaftAtTheStart) {
  test::TempFolder dir;
  const auto s = io::load_scenario(dir.write("rcm.yaml", rcm_scenario()));
  ASSERT_TRUE(s.problem.remote_centre.has_value());
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.problem.remote_centre->frame(), 7);
  EXPECT_NEAR(
      (s.problem.remote_centre->shaft_end.offset_in_frame_m - s.problem.remote_centre->shaft_start.offset_in_frame_m)
          .norm(),
      0.25, 1e-12);
}

TEST(ScenarioConstraintKeys, RemoteCentreErrorsNameTheirKey) {
  expect_error(rcm_scenario(replace(kRcm, "    trocar_along_shaft_m: 0.15\n",
                                    "    trocar_along_shaft_m: 0.15\n    trocar_m: [1, 0, 0]\n")),
               "task.remote_centre.trocar_along_shaft_m", "trocar_along_shaft_m", "got both");
  expect_error(rcm_scenario(replace(kRcm, "trocar_along_shaft_m: 0.15", "trocar_along_shaft_m: 0.3")),
               "task.remote_centre.trocar_along_shaft_m", "trocar_along_shaft_m", "along the shaft");
  expect_error(rcm_scenario(replace(kRcm, "shaft_end_mm: [0, 0, 250]", "shaft_end_mm: [0, 0, 0.5]")),
               "task.remote_centre.shaft_end_mm", "shaft_end_mm", "at least 1 mm");
  expect_error(rcm_scenario(replace(kRcm, "link: right_hand", "link: right_upper_shoulder")), "task.remote_centre",
               "remote_centre:", "frame 3 or later");
  // KC takes a remote centre only on its own: with a holonomic constraint too, the KC block is refused.
  std::string both = replace(base_scenario(), "methods:\n", kRcm + "methods:\n");
  both = replace(both, "    k_b: 5\n", "");
  expect_error(both, "methods.kc.type", "type: kc", "needs qp or sqp");
}

}  // namespace
}  // namespace holotrack
