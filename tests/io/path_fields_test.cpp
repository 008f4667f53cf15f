// The keys of a sinusoid path and a waypoint path (task::sinusoid_path_fields, sinusoid_term_fields,
// waypoint_path_fields) as the scenario reader uses them: every spelling reaches its member with its unit's factor
// (checked against the closed form a sin(omega t + phase) computed here), the key lists the errors give are the
// ones written out here, in the order users have seen them, and each bad value fails at its own line.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "holotrack/io/scenario.hpp"
#include "holotrack/task/path_fields.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

using test::base_scenario;
using test::expect_load_error;
using test::replace;

constexpr double kPi = std::numbers::pi;

// base_scenario() with task.trajectory's body (after its `type:` line) replaced by `body`.
std::string with_trajectory(const std::string& type, const std::string& body) {
  return replace(base_scenario(), "    type: thesis_4_9\n", "    type: " + type + "\n" + body);
}

Eigen::Vector3d position_at(const io::Scenario& s, double t_s) { return s.problem.trajectory->position_m(t_s); }

// The 1e-15 m tolerances: both sides are a handful of double operations on numbers of order 1 m.
TEST(PathFields, EverySpellingOfASinusoidPathReachesItsMember) {
  const auto plain = test::load_text(with_trajectory("sinusoids", ""));  // p_d(t) = p(0)
  const auto written = test::load_text(with_trajectory("sinusoids",
                                                       "    offset_mm: [1, 2, 3]\n"
                                                       "    x: [{amplitude_mm: 15, omega_radps: 0.5, phase_deg: 90}]\n"
                                                       "    y: [{amplitude_m: 0.01, omega_radps: 1, phase_rad: 0.25}]\n"
                                                       "    z: [{amplitude_m: 0.02, omega_radps: 2}]\n"));
  for (const double t : {0.0, 0.7, 3.1}) {
    const Eigen::Vector3d expected(1e-3 + 0.015 * std::sin(0.5 * t + kPi / 2), 2e-3 + 0.01 * std::sin(t + 0.25),
                                   3e-3 + 0.02 * std::sin(2 * t));
    EXPECT_LT((position_at(written, t) - position_at(plain, t) - expected).norm(), 1e-15) << "t = " << t;
  }
}

TEST(PathFields, AnOrientationsSinusoidIsInRadians) {
  const std::string full_pose = replace(
      test::thesis_4_5_scenario_head("rpy", "4", false) + "methods:\n  - name: kc\n    type: kc\n    kp_per_s: 3\n",
      "  constraints:\n", "  position_only: false\n  orientation:\n    type: ORIENTATION\n  constraints:\n");
  const auto plain = test::load_text(replace(full_pose, "ORIENTATION", "sinusoids"));
  const auto written = test::load_text(replace(full_pose, "ORIENTATION",
                                               "sinusoids\n"
                                               "    offset_deg: [1, 0, 0]\n"
                                               "    yaw: [{amplitude_deg: 10, omega_radps: 1, phase_deg: 30}]"));
  Eigen::Vector3d a, b, rate;
  for (const double t : {0.0, 1.3}) {
    plain.problem.orientation_rpy->evaluate(t, a, rate);
    written.problem.orientation_rpy->evaluate(t, b, rate);
    const Eigen::Vector3d expected(kPi / 180, 0.0, 10 * kPi / 180 * std::sin(t + kPi / 6));
    EXPECT_LT((b - a - expected).norm(), 1e-15) << "t = " << t;
  }
}

TEST(PathFields, TheKeyListsAreTheOnesUsersHaveSeen) {
  expect_load_error(with_trajectory("sinusoids", "    offset: [0, 0, 0]\n"), "task.trajectory.offset",
                    "offset:", "expected one of: type, offset_m, offset_mm, x, y, z");
  expect_load_error(with_trajectory("sinusoids", "    x: [{amplitude_mm: 1, omega_radps: 1, phase: 0}]\n"),
                    "task.trajectory.x[1].phase", "x: [",
                    "expected one of: amplitude_m, amplitude_mm, omega_radps, phase_rad, phase_deg");
  expect_load_error(
      with_trajectory("waypoints", "    points_m: [[0, 0, 0, 0]]\n    relativ: true\n"), "task.trajectory.relativ",
      "relativ:", "(did you mean 'relative'?); expected one of: type, points_m, points_mm, file, relative");
  // The tables hold what the lists above spell, in that order.
  using task::PathQuantity;
  EXPECT_EQ(task::sinusoid_path_fields(PathQuantity::Angles).size(), 4u);  // offset, roll, pitch, yaw
  EXPECT_EQ(task::waypoint_path_fields(PathQuantity::Angles).size(), 2u);  // points, relative: no file
}

TEST(PathFields, EachBadValueFailsAtItsLine) {
  expect_load_error(with_trajectory("sinusoids", "    y:\n      - {amplitude_mm: 1, omega_radps: fast}\n"),
                    "task.trajectory.y[1].omega_radps", "omega_radps: fast", "expected a number");
  expect_load_error(with_trajectory("sinusoids", "    z:\n      - {omega_radps: 1}\n"), "task.trajectory.z[1]",
                    "omega_radps: 1", "missing key: expected one of amplitude_m or amplitude_mm");
  expect_load_error(with_trajectory("sinusoids", "    x:\n      - {amplitude_m: 1, omega_radps: 1, phase_deg: .inf}\n"),
                    "task.trajectory.x[1].phase_deg", "phase_deg", "expected a finite number");
  expect_load_error(with_trajectory("waypoints", "    points_m: [[0, 0, 0, 0]]\n    relative: maybe\n"),
                    "task.trajectory.relative", "relative: maybe", "expected true or false");
  const auto absolute =
      test::load_text(with_trajectory("waypoints", "    points_m: [[0, 0.5, 0, 1]]\n    relative: false\n"));
  EXPECT_LT((position_at(absolute, 2.0) - Eigen::Vector3d(0.5, 0, 1)).norm(), 1e-15);  // not moved to p(0)
}

}  // namespace
}  // namespace holotrack
