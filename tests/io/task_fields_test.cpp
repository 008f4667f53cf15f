// The scalars of `task:` (task::task_fields()): each bad value fails at its own line and key with the text it had
// before the table (written out here, not taken from the table), the same rule holds without YAML
// (TrackingProblem::first_problem), and with two errors in one file the first reported is the first read.
#include <gtest/gtest.h>

#include <algorithm>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/task/task_fields.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

using test::base_scenario;
using test::expect_load_error;
using test::replace;

struct BadValue {
  std::string key;      // under task:
  std::string value;    // the text written
  std::string message;  // the whole message expected
};

// Each number field of the table, below its range, with today's message.
const std::vector<BadValue> kBadValues{
    {"period_s", "0", "expected a sampling period T > 0 s, got 0"},
    {"period_s", "-0.01", "expected a sampling period T > 0 s, got -0.01"},
    {"duration_s", "0", "expected a duration > 0 s, got 0"},
    {"duration_s", "-2.5", "expected a duration > 0 s, got -2.5"},
    {"constraint_feedback_per_s", "-0.5", "expected a constraint feedback gain k_c >= 0 1/s (0: off), got -0.5"},
};

// base_scenario() with task.<key> set to value (inserted after period_s when the base does not give it).
std::string with_task_value(const std::string& key, const std::string& value) {
  const std::string b = base_scenario();
  if (key == "period_s") return replace(b, "  period_s: 0.05\n", "  period_s: " + value + "\n");
  if (key == "duration_s") return replace(b, "  duration_s: 40\n", "  duration_s: " + value + "\n");
  return replace(b, "  period_s: 0.05\n", "  period_s: 0.05\n  " + key + ": " + value + "\n");
}

TEST(TaskFields, EachBadNumberFailsAtItsLineAndKey) {
  for (const auto& bad : kBadValues) {
    const std::string text = with_task_value(bad.key, bad.value);
    expect_load_error(text, "task." + bad.key, "  " + bad.key + ": " + bad.value, bad.message);
    try {
      test::load_text(text);
    } catch (const Error& e) {
      EXPECT_EQ(e.message(), bad.message);  // the whole text, not a fragment
    }
  }
  // Every number field of the table has a case above: a new field needs its own.
  for (const auto& f : task::task_fields()) {
    if (f.kind != io::FieldKind::Number) continue;
    EXPECT_TRUE(std::any_of(kBadValues.begin(), kBadValues.end(), [&](const BadValue& b) { return b.key == f.key; }))
        << f.key << " has no bad-value case";
  }
}

TEST(TaskFields, RequiredKeysAndFlags) {
  expect_load_error(replace(base_scenario(), "  period_s: 0.05\n", ""), "task", "task:", "missing key 'period_s'");
  expect_load_error(replace(base_scenario(), "  duration_s: 40\n", ""), "task", "task:", "missing key 'duration_s'");
  expect_load_error(replace(base_scenario(), "  position_only: true\n", "  position_only: 3\n"), "task.position_only",
                    "position_only: 3", "expected true or false");
  // Given, the values reach the problem and the run.
  const io::Scenario s = test::load_text(
      replace(with_task_value("constraint_feedback_per_s", "1.5"), "  period_s: 0.05\n", "  period_s: 0.02\n"));
  EXPECT_EQ(s.problem.period_s, 0.02);
  EXPECT_EQ(s.duration_s, 40.0);
  EXPECT_TRUE(s.problem.position_only);
  ASSERT_TRUE(s.problem.constraint_feedback_per_s.has_value());
  EXPECT_EQ(*s.problem.constraint_feedback_per_s, 1.5);
  // Not given: k_c = 0.2 / T (docs/methods.md).
  const io::Scenario d = test::load_text(base_scenario());
  EXPECT_FALSE(d.problem.constraint_feedback_per_s.has_value());
  EXPECT_DOUBLE_EQ(d.problem.constraint_gain_per_s(), 0.2 / 0.05);
}

// The same rule without a file: the problem's own check names the field, with the message the reader gives.
TEST(TaskFields, TheProblemChecksTheSameRules) {
  const io::Scenario s = test::load_text(base_scenario());
  for (const auto& bad : kBadValues) {
    if (bad.key == "duration_s") continue;  // the run's, not the problem's
    task::TrackingProblem p = s.problem;
    const double x = std::stod(bad.value);
    if (bad.key == "period_s") p.period_s = x;
    if (bad.key == "constraint_feedback_per_s") p.constraint_feedback_per_s = x;
    const auto problem = p.first_problem();
    ASSERT_TRUE(problem.has_value()) << bad.key;
    EXPECT_EQ(p.key_of(problem->path), bad.key);
    EXPECT_EQ(problem->message, bad.message);
    try {
      p.validate("programmatic");
      ADD_FAILURE() << "validated " << bad.key << " = " << bad.value;
    } catch (const Error& e) {
      EXPECT_EQ(e.where().key, bad.key) << e.what();
      EXPECT_EQ(e.message(), bad.message);
    }
  }
}

// Two errors in one file: the first reported is the first read (the task's scalars in the table's order, the
// sections in the loader's order), however the file orders the keys.
TEST(TaskFields, TwoErrorsReportTheFirstReadWhateverTheFileOrder) {
  const std::string b = base_scenario();
  const std::string both =
      replace(replace(b, "  period_s: 0.05\n", "  period_s: 0\n"), "  duration_s: 40\n", "  duration_s: -1\n");
  expect_load_error(both, "task.period_s", "period_s: 0", "T > 0 s");
  // duration_s written above period_s: still period_s, the first of the table.
  const std::string swapped =
      replace(replace(b, "  period_s: 0.05\n", ""), "  duration_s: 40\n", "  duration_s: -1\n  period_s: 0\n");
  ASSERT_LT(test::line_of(swapped, "duration_s: -1"), test::line_of(swapped, "period_s: 0"));
  expect_load_error(swapped, "task.period_s", "period_s: 0", "T > 0 s");
  // A bad method setting and a bad period: the task section is read before the methods, wherever they are written.
  const std::string method_bad = replace(b, "    alpha: 0.9\n", "    alpha: 2\n");
  expect_load_error(replace(method_bad, "  period_s: 0.05\n", "  period_s: 0\n"), "task.period_s", "period_s: 0",
                    "T > 0 s");
  const auto methods_at = method_bad.find("methods:\n");
  const std::string methods_first = method_bad.substr(methods_at) + method_bad.substr(0, methods_at);
  expect_load_error(replace(methods_first, "  period_s: 0.05\n", "  period_s: 0\n"), "task.period_s", "period_s: 0",
                    "T > 0 s");
  expect_load_error(methods_first, "methods.sqp.alpha", "alpha: 2", "expected");  // alone, it is reported
}

}  // namespace
}  // namespace holotrack
