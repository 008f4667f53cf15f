// Rules that live once in the task, model and control layers and return where they failed as data: the reader puts
// each error at the YAML node of that value (line and key found here by searching the text the test wrote), with
// the rule's own text; the same rules refuse a struct built without a file, keyed by the same path.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "holotrack/control/kinematic_control.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/model/robot.hpp"
#include "holotrack/task/obstacles.hpp"
#include "holotrack/task/problem_rules.hpp"
#include "holotrack/task/waypoint_trajectory.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

using test::base_scenario;
using test::expect_load_error;
using test::replace;

// base_scenario() (elbow constraint, kc and sqp) with an obstacles section holding one shape and one body.
std::string with_obstacles(const std::string& shape, const std::string& body_radius = "radius_m: 0.02",
                           const std::string& body_link = "right_wrist") {
  return replace(base_scenario(), "methods:\n",
                 "obstacles:\n"
                 "  enforce: false\n"
                 "  shapes:\n"
                 "    - name: s\n"
                 "      " +
                     shape +
                     "\n"
                     "  bodies:\n"
                     "    - name: b\n"
                     "      from: {link: " +
                     body_link +
                     "}\n"
                     "      " +
                     body_radius + "\n" + "methods:\n");
}

TEST(LocatedRules, ObstacleShapesAndBodiesFailAtTheirNodes) {
  expect_load_error(with_obstacles("sphere: {center_m: [1, 0, 0], radius_m: -0.1}"), "obstacles.shapes.s.sphere",
                    "sphere:", "expected a radius >= 0");
  expect_load_error(with_obstacles("capsule: {a_m: [1, 0, 0], b_m: [1, 0, 1], radius_mm: -5}"),
                    "obstacles.shapes.s.capsule", "capsule:", "expected a radius >= 0");
  expect_load_error(with_obstacles("plane: {normal: [0, 0, 0], point_m: [0, 0, 0]}"), "obstacles.shapes.s.plane.normal",
                    "plane:", "expected a non-zero normal (pointing to the free side)");
  // A normal this short cannot be normalised: the same error, before the point (missing here) is read.
  expect_load_error(with_obstacles("plane: {normal: [0, 0, 1e-10]}"), "obstacles.shapes.s.plane.normal",
                    "plane:", "non-zero normal");
  expect_load_error(with_obstacles("sphere: {center_m: [1, 0, 0], radius_m: 0.1}", "radius_mm: -1"),
                    "obstacles.bodies.b.radius_mm", "radius_mm: -1", "expected a radius >= 0");
  expect_load_error(with_obstacles("sphere: {center_m: [1, 0, 0], radius_m: 0.1}", "radius_m: 0.02", "left_hand"),
                    "obstacles.bodies.b.from.link", "left_hand", "link 'left_hand' is not on the chain");
}

TEST(LocatedRules, ObstacleRulesHoldWithoutAFile) {
  const io::Scenario s = test::load_text(with_obstacles("sphere: {center_m: [1, 0, 0], radius_m: 0.1}"));
  struct Case {
    geometry::Shape shape;
    double body_radius_m;
    std::string key, message;
  };
  const std::vector<Case> cases{
      {geometry::Sphere{Eigen::Vector3d(1, 0, 0), -0.1}, 0.02, "obstacles.shapes.s.sphere", "expected a radius >= 0"},
      {geometry::Capsule{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, NAN), 0.1}, 0.02, "obstacles.shapes.s.capsule",
       "expected finite end points"},
      {geometry::Plane{Eigen::Vector3d(0, 0, 2), 0.0}, 0.02, "obstacles.shapes.s.plane.normal",
       "expected a non-zero normal (pointing to the free side)"},
      {geometry::Sphere{Eigen::Vector3d(1, 0, 0), 0.1}, -1.0, "obstacles.bodies.b.radius", "expected a radius >= 0"},
  };
  for (const auto& c : cases) {
    task::ObstacleSet set = s.problem.obstacles;
    set.obstacles[0].shape = c.shape;
    set.bodies[0].radius_m = c.body_radius_m;
    try {
      set.validate("programmatic");
      ADD_FAILURE() << "validated, expected " << c.key;
    } catch (const Error& e) {
      EXPECT_EQ(e.where().key, c.key) << e.what();
      EXPECT_EQ(e.message(), c.message);
    }
  }
  EXPECT_FALSE(s.problem.obstacles.first_problem().has_value());  // the loaded set itself holds
}

// KC's support rules return the path of what it cannot take: the error is at the method's type, naming that key.
TEST(LocatedRules, KcSupportNamesTheTaskKey) {
  const std::string b = base_scenario();
  // right_wrist is the child of right_w2, the 7th joint: frame 7 (the URDF).
  const std::string second_link = replace(b, "      rows: [[1, 0, 0, 0, 0, 0]]\n",
                                          "      rows: [[1, 0, 0, 0, 0, 0]]\n"
                                          "    - name: wrist_plane\n"
                                          "      link: right_wrist\n"
                                          "      rows: [[0, 0, 1, 0, 0, 0]]\n");
  expect_load_error(second_link, "methods.kc.type", "type: kc",
                    "KC supports constraints on one link only; use qp or sqp (the constrained Jacobian of thesis 2.5 "
                    "has one link b; constraint 'elbow_plane' is on frame 4, 'wrist_plane' on frame 7) "
                    "(task.constraints.wrist_plane)");
  // thesis_fit holds for a constraint on frame 4 only.
  expect_load_error(replace(replace(b, "    k_b: 5\n", "    k_b: 5\n    gradients: thesis_fit\n"),
                            "link: right_lower_elbow", "frame: 5"),
                    "methods.kc.type", "type: kc", "and a constraint on frame 5 (task.gradients)");
  const std::string with_rcm = replace(b, "  constraints:\n",
                                       "  remote_centre:\n"
                                       "    link: right_hand\n"
                                       "    shaft_start_m: [0, 0, 0]\n"
                                       "    shaft_end_mm: [0, 0, 250]\n"
                                       "    trocar_along_shaft_m: 0.15\n"
                                       "  constraints:\n");
  expect_load_error(with_rcm, "methods.kc.type", "type: kc", "(task.constraints.elbow_plane)");
  // The same rules on the problem, without the scenario's key spelling: the path as data.
  task::TrackingProblem p =
      test::load_text(replace(second_link, "  - name: kc\n    type: kc\n    k_b: 5\n", "")).problem;
  const auto bad = control::KinematicControl::support_problem(p, control::KcSettings{});
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->path, (task::FieldPath{{"constraints", 1}}));
  EXPECT_EQ(p.key_of(bad->path), "constraints.wrist_plane");
}

TEST(LocatedRules, LinksOffTheChainFailAtTheLinkKey) {
  const std::string b = base_scenario();
  expect_load_error(replace(b, "  constraints:\n",
                            "  remote_centre:\n"
                            "    link: left_hand\n"
                            "    shaft_start_m: [0, 0, 0]\n"
                            "    shaft_end_mm: [0, 0, 250]\n"
                            "    trocar_along_shaft_m: 0.15\n"
                            "  constraints:\n"),
                    "task.remote_centre.link", "link: left_hand", "link 'left_hand' is not on the chain (links: ");
}

TEST(LocatedRules, LimitRulesReportTheJoint) {
  model::JointLimits limits;
  limits.position_lower = Eigen::VectorXd::Constant(3, -1.0);
  limits.position_upper = Eigen::VectorXd::Constant(3, 1.0);
  limits.velocity_max = Eigen::VectorXd::Constant(3, 2.0);
  EXPECT_FALSE(model::limits_problem(limits, 3).has_value());
  EXPECT_EQ(model::limits_problem(limits, 4)->joint, -1);  // sizes
  model::JointLimits crossed = limits;
  crossed.position_lower[2] = 1.5;
  const auto bad = model::limits_problem(crossed, 3);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->joint, 2);
  EXPECT_NE(bad->message.find("expected lower <= upper"), std::string::npos);
  model::JointLimits still = limits;
  still.velocity_max[1] = 0.0;
  EXPECT_EQ(model::limits_problem(still, 3)->joint, 1);
  try {
    model::validate_limits(still, 3, "urdf");
    ADD_FAILURE() << "validated a zero velocity limit";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "limits[2]");  // 1-based
  }
}

// model.limits overrides written one item a line: model::limits_problem's joint places the error at that item.
std::string with_limits(const std::string& key, const std::vector<std::string>& items) {
  std::string list = "  limits:\n    " + key + ":\n";
  for (const auto& item : items) list += "      - " + item + "\n";
  return replace(base_scenario(), "  tip_link: thesis_end_effector\n", "  tip_link: thesis_end_effector\n" + list);
}

TEST(LocatedRules, LimitOverridesFailAtTheJointsItem) {
  expect_load_error(with_limits("velocity_max_radps", {"2", "2", "2", "2", "-1.5 # bad", "4", "4"}),
                    "model.limits.velocity_max_radps[5]", "-1.5 # bad", "expected a velocity limit > 0, got -1.5");
  // The URDF's lower limit of joint 4 (Table 4.1) is above -1: the upper override crosses it. The expected text
  // spells that lower limit from the robot the URDF gives, not from the reader.
  const double lower_4 = test::load_text(base_scenario()).problem.robot->limits().position_lower[3];
  ASSERT_GT(lower_4, -1.0);
  std::ostringstream lower_text;
  lower_text << "got lower " << lower_4 << " rad";
  const std::vector<std::string> upper{"1.7", "1.04", "3.05", "-1 # crossed", "3.05", "2.09", "3.05"};
  expect_load_error(with_limits("position_upper_rad", upper), "model.limits.position_upper_rad[4]", "-1 # crossed",
                    "expected lower <= upper for joint 4 '");
  expect_load_error(with_limits("position_upper_rad", upper), "model.limits.position_upper_rad[4]", "-1 # crossed",
                    lower_text.str() + " (");
  // Rule order: velocity before position order, as the reader checked before the rule moved to the model.
  std::string both = replace(with_limits("position_upper_rad", upper), "  limits:\n",
                             "  limits:\n    velocity_max_radps: [2, 2, 2, 2, 2, 0, 4] # zero\n");
  expect_load_error(both, "model.limits.velocity_max_radps[6]", "# zero", "expected a velocity limit > 0, got 0");
}

// base_scenario() with its trajectory as the waypoint rows given, one a line.
std::string with_waypoints(const std::string& rows) {
  return replace(base_scenario(), "    type: thesis_4_9\n", "    type: waypoints\n    points_m:" + rows);
}

TEST(LocatedRules, WaypointRulesFailAtTheirRow) {
  expect_load_error(with_waypoints(" []\n"), "task.trajectory.points_m", "points_m: []",
                    "expected at least one waypoint [t_s, x, y, z], got none");
  expect_load_error(with_waypoints("\n      - [0, 0, 0, 0]\n      - [1, 0, 0, 0.01]\n      - [1, 0, 0, 0.02]\n"),
                    "task.trajectory.points_m[3]", "[1, 0, 0, 0.02]",
                    "expected times that increase strictly, got t = 1 s after 1 s");
  // The same rule refuses a path built without a file, keyed by the same list.
  auto key_of = [](const std::vector<task::Waypoint>& points) {
    try {
      task::WaypointTrajectory path(points, Eigen::Vector3d::Zero());
      ADD_FAILURE() << "built a path that breaks a waypoint rule";
    } catch (const Error& e) {
      return e.where().key + ": " + e.message();
    }
    return std::string();
  };
  EXPECT_EQ(key_of({}), "waypoints: expected at least one waypoint, got none");
  EXPECT_EQ(key_of({{0.0, Eigen::Vector3d::Zero()}, {2.0, Eigen::Vector3d::Zero()}, {0.5, Eigen::Vector3d::Zero()}}),
            "waypoints[3]: expected times that increase strictly, got t = 0.5 s after 2 s");
  const auto none = task::waypoints_problem({}, "after the header");
  ASSERT_TRUE(none.has_value());
  EXPECT_FALSE(none->row.has_value());
  EXPECT_EQ(none->message, "expected at least one waypoint after the header, got none");
}

// A tip link not below the base is the scenario's mistake: the error sits at model.tip_link and cites the tip link's
// line in the URDF (found here by searching the URDF's text).
TEST(LocatedRules, ChainSelectionFailsAtTheScenarioKey) {
  const std::string text = replace(replace(base_scenario(), "base_link: base", "base_link: thesis_end_effector"),
                                   "tip_link: thesis_end_effector", "tip_link: right_wrist");
  std::ifstream urdf(test::thesis_urdf());
  std::stringstream urdf_text;
  urdf_text << urdf.rdbuf();
  const int wrist_line = test::line_of(urdf_text.str(), "<link name=\"right_wrist\"");
  ASSERT_GT(wrist_line, 0);
  expect_load_error(text, "model.tip_link", "tip_link: right_wrist",
                    "tip link 'right_wrist' is not below base link 'thesis_end_effector' (" + test::thesis_urdf() +
                        ":" + std::to_string(wrist_line) + ": link 'right_wrist': see the URDF)");
  expect_load_error(replace(base_scenario(), "base_link: base", "base_link: nowhere"), "model.base_link",
                    "base_link: nowhere", "no link named 'nowhere' in the URDF '" + test::thesis_urdf() + "'");
}

}  // namespace
}  // namespace holotrack
