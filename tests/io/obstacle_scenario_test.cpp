// The obstacles section: shapes and bodies load with the values written (units converted, plane normal
// normalised), and bad input is refused with the key named.
#include <gtest/gtest.h>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

const std::string kExample = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/obstacle.yaml";

TEST(ObstacleScenario, LoadsShapesAndBodies) {
  const auto s =
      io::load_scenario(kExample, {{"obstacles.shapes",
                                    "[{name: post, capsule: {a_mm: [0, 0, 0], b_m: [0, 0, 1], radius_mm: 40}},"
                                    " {name: wall, plane: {normal: [0, 3, 4], point_m: [0, 1, 0]}}]"}});
  const auto& set = s.problem.obstacles;
  EXPECT_DOUBLE_EQ(set.min_distance_m, 0.01);
  EXPECT_DOUBLE_EQ(set.influence_distance_m, 0.06);
  EXPECT_DOUBLE_EQ(set.damper_speed_mps, 0.05);
  ASSERT_EQ(set.obstacles.size(), 2u);
  const auto& post = std::get<geometry::Capsule>(set.obstacles[0].shape);
  EXPECT_EQ(post.b_m, Eigen::Vector3d(0, 0, 1));
  EXPECT_DOUBLE_EQ(post.radius_m, 0.04);
  const auto& wall = std::get<geometry::Plane>(set.obstacles[1].shape);
  EXPECT_LT((wall.normal - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(wall.offset_m, 0.6);
  ASSERT_EQ(set.bodies.size(), 2u);
  // the tool body is a sphere at the tip point: both ends at the end effector
  kinematics::Workspace ws(*s.problem.robot);
  kinematics::compute_forward(*s.problem.robot, s.start_q, ws);
  EXPECT_LT(
      (kinematics::point_position_m(ws, set.bodies[0].from) - kinematics::point_position_m(ws, s.problem.tip)).norm(),
      1e-12);
  EXPECT_EQ(set.pair_name(1), "tool_wall_distance_m");
}

void expect_error(const std::vector<std::pair<std::string, std::string>>& overrides, const std::string& key,
                  const std::string& words) {
  test::expect_override_error(kExample, overrides, key, words);
}

TEST(ObstacleScenario, BadInputIsRefusedWithItsKey) {
  expect_error({{"obstacles.shapes", "[{name: w, plane: {normal: [0, 0, 0], point_m: [0, 0, 0]}}]"}}, "normal",
               "non-zero normal");
  expect_error(
      {{"obstacles.shapes",
        "[{name: w, sphere: {center_m: [0, 0, 0], radius_m: 1}, plane: {normal: [0, 0, 1], point_m: [0, 0, 0]}}]"}},
      "obstacles.shapes", "exactly one of");
  expect_error({{"obstacles.influence_distance_mm", "5"}}, "obstacles", "above min_distance");
  expect_error({{"obstacles.bodies", "[{name: b, from: {link: no_such_link}, radius_m: 0.1}]"}}, "obstacles.bodies",
               "no_such_link");
  expect_error({{"obstacles.bodies", "[{name: ball, from: {link: right_wrist}, radius_m: 0.1}]"}}, "name", "unique");
  expect_error({{"obstacles.shapes", "[{name: s, sphere: {center_m: [0, 0, 0], radius_m: -1}}]"}}, "sphere",
               "radius >= 0");
  // kc has no inequality constraints: refused at its type key.
  expect_error({{"methods", "[{name: m, type: kc}]"}}, "methods.m.type", "kc has no inequality constraints");
}

}  // namespace
}  // namespace holotrack
