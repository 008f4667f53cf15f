// task.orientation: each type loads with the values written, relative to the start RPY where documented, and bad
// input is refused with the key named.
#include <gtest/gtest.h>

#include <numbers>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

const std::string kExample = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/full_pose.yaml";

Eigen::Vector3d start_rpy(const io::Scenario& s) {
  kinematics::Workspace ws(*s.problem.robot);
  kinematics::compute_forward(*s.problem.robot, s.start_q, ws);
  return kinematics::rpy_from_rotation(kinematics::point_rotation(ws, s.problem.tip));
}

Eigen::Vector3d rpy_at(const io::Scenario& s, double t) {
  Eigen::Vector3d rpy, rate;
  s.problem.orientation_rpy->evaluate(t, rpy, rate);
  return rpy;
}

TEST(OrientationScenario, SinusoidsAreRelativeToTheStartOrientation) {
  const auto s = io::load_scenario(kExample);
  EXPECT_LT((rpy_at(s, 0.0) - start_rpy(s)).norm(), 1e-15);
  const Eigen::Vector3d d = rpy_at(s, 2.5) - start_rpy(s);  // roll 0.1 sin(2 pi 2.5/20), yaw 0.15 sin(2 pi 2.5/10)
  EXPECT_NEAR(d.x(), 0.1 * std::sin(std::numbers::pi / 4), 1e-15);
  EXPECT_NEAR(d.y(), 0.0, 1e-15);
  EXPECT_NEAR(d.z(), 0.15, 1e-15);
}

TEST(OrientationScenario, ConstantWaypointsAndHold) {
  const auto c = io::load_scenario(kExample, {{"task.orientation", "{type: constant, rpy_deg: [10, 20, 30]}"}});
  EXPECT_LT((rpy_at(c, 3.0) - Eigen::Vector3d(10, 20, 30) * std::numbers::pi / 180).norm(), 1e-15);
  const auto w = io::load_scenario(
      kExample, {{"task.orientation", "{type: waypoints, points_rad: [[0, 0, 0, 0], [4, 0.1, -0.1, 0.2]]}"}});
  EXPECT_LT((rpy_at(w, 4.0) - start_rpy(w) - Eigen::Vector3d(0.1, -0.1, 0.2)).norm(), 1e-15);
  const auto h = io::load_scenario(kExample, {{"task.orientation", "{type: hold}"}});
  EXPECT_FALSE(h.problem.orientation_rpy);
}

void expect_error(const std::vector<std::pair<std::string, std::string>>& overrides, const std::string& key,
                  const std::string& words) {
  test::expect_override_error(kExample, overrides, key, words);
}

TEST(OrientationScenario, BadInputIsRefusedWithItsKey) {
  expect_error({{"task.position_only", "true"}, {"methods.kc.kp_per_s", "[1, 1, 1]"}}, "task.orientation",
               "position_only: false");
  expect_error({{"task.orientation", "{type: constant, rpy_deg: [0, 89, 0]}"}}, "task.orientation", "singular");
  expect_error({{"task.orientation", "{type: spin}"}}, "task.orientation.type", "spin");
  expect_error({{"task.orientation", "{type: waypoints, points_rad: [[1, 0, 0, 0], [1, 0, 0, 0]]}"}},
               "task.orientation.points_rad", "increase");
}

}  // namespace
}  // namespace holotrack
