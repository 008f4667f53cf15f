// TrackingProblem::validate for the constraint features: rows fewer than joints with the remote centre counted,
// thesis 2.5's m < b over all constraints up to a link, the remote centre's own rules and the feedback gain.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "holotrack/error.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

std::string error_key(const task::TrackingProblem& p) {
  try {
    p.validate("");
  } catch (const Error& e) {
    return e.where().key + ": " + e.message();
  }
  return "";
}

task::HolonomicConstraint row_on(const model::Robot& robot, const std::string& name, int frame, int axis) {
  task::HolonomicConstraint c;
  c.name = name;
  c.point = robot.point_on_frame(name, frame, Eigen::Vector3d::Zero());
  c.D = Eigen::MatrixXd::Zero(1, 6);
  c.D(0, axis) = 1.0;
  c.vd = task::ConstraintVelocity::zero(1);
  return c;
}

TEST(TrackingProblem, CountsRowsUpToEachLinkAndTheRemoteCentre) {
  auto p = test::thesis_4_5_problem();  // one row on frame 4
  EXPECT_EQ(error_key(p), "");
  p.constraints.push_back(row_on(*p.robot, "a", 3, 1));
  p.constraints.push_back(row_on(*p.robot, "b", 3, 2));
  p.constraints.push_back(row_on(*p.robot, "f", 2, 0));  // 4 rows act on joints 1..4: m < b fails at frame 4
  EXPECT_EQ(error_key(p).rfind("constraints: expected fewer constraint rows on frames 1..4", 0), 0u) << error_key(p);
  p.constraints.pop_back();
  EXPECT_EQ(error_key(p), "");
  p.constraints.resize(1);
  task::RemoteCentre rcm;
  rcm.shaft_start = p.robot->point_on_frame("p1", 7, Eigen::Vector3d::Zero());
  rcm.shaft_end = p.robot->point_on_frame("p2", 7, Eigen::Vector3d(0, 0, 0.2));
  p.remote_centre = rcm;
  EXPECT_EQ(error_key(p), "");  // 2 + 2 rows < 7
  p.constraints.push_back(row_on(*p.robot, "c", 6, 0));
  p.constraints.push_back(row_on(*p.robot, "d", 6, 1));
  p.constraints.push_back(row_on(*p.robot, "e", 6, 2));
  EXPECT_EQ(error_key(p), "");                           // 4 + 2 rows < 7
  p.constraints.push_back(row_on(*p.robot, "g", 5, 0));  // 5 + 2 = 7 rows for 7 joints
  EXPECT_NE(error_key(p).find("the remote centre counts 2"), std::string::npos) << error_key(p);
}

TEST(TrackingProblem, RefusesABentShaftAndANegativeGain) {
  auto p = test::thesis_4_5_problem();
  task::RemoteCentre rcm;
  rcm.shaft_start = p.robot->point_on_frame("p1", 6, Eigen::Vector3d::Zero());
  rcm.shaft_end = p.robot->point_on_frame("p2", 7, Eigen::Vector3d(0, 0, 0.2));
  p.remote_centre = rcm;
  EXPECT_EQ(error_key(p).rfind("remote_centre.shaft_end: expected both shaft points on one link", 0), 0u)
      << error_key(p);
  p.remote_centre.reset();
  p.constraint_feedback_per_s = -1.0;
  EXPECT_EQ(error_key(p).rfind("constraint_feedback_per_s:", 0), 0u) << error_key(p);
}

// first_problem reports where a rule failed as a path of members and items (the data the scenario reader places
// errors by); key_of spells it as the scenario's keys, 1-based and with the constraint's name.
TEST(TrackingProblem, FirstProblemGivesTheFieldPathOfTheValue) {
  auto p = test::thesis_4_5_problem();
  EXPECT_FALSE(p.first_problem());
  p.constraints.push_back(row_on(*p.robot, "wrist", 6, 1));
  p.constraints[1].D(0, 1) = 2.0;  // not a unit row
  const auto row = p.first_problem();
  ASSERT_TRUE(row);
  EXPECT_EQ(row->path, (task::FieldPath{{"constraints", 1}, {"D", 0}}));
  EXPECT_EQ(p.key_of(row->path), "constraints.wrist.D[1]");
  p.constraints.pop_back();
  model::JointLimits limits = p.robot->limits();
  limits.velocity_max[2] = HUGE_VAL;  // as a URDF joint without <limit velocity>
  p.robot = std::make_shared<const model::Robot>(p.robot->with_limits(limits));
  const auto velocity = p.first_problem();
  ASSERT_TRUE(velocity);
  EXPECT_EQ(velocity->path, (task::FieldPath{{"limits"}, {"velocity_max", 2}}));
  EXPECT_EQ(p.key_of(velocity->path), "limits.velocity_max[3]");
  EXPECT_EQ(error_key(p), "limits.velocity_max[3]: " + velocity->message);
}

}  // namespace
}  // namespace holotrack
