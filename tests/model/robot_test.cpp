// Robot: limits validation, points on frames, joint lookup.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "holotrack/error.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

void expect_error(const std::function<void()>& fn, const std::string& part) {
  try {
    fn();
    ADD_FAILURE() << "expected holotrack::Error mentioning '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Robot, WithLimitsValidates) {
  const model::Robot robot = test::baxter_thesis();
  const model::JointLimits good = robot.limits();
  model::JointLimits shorter = good;
  shorter.position_lower.conservativeResize(6);
  expect_error([&] { (void)robot.with_limits(shorter); }, "expected 7 values");
  model::JointLimits crossed = good;
  crossed.position_lower[2] = 1.0;
  crossed.position_upper[2] = 0.5;
  expect_error([&] { (void)robot.with_limits(crossed); }, "limits[3]");
  model::JointLimits nan = good;
  nan.position_upper[0] = std::numeric_limits<double>::quiet_NaN();
  expect_error([&] { (void)robot.with_limits(nan); }, "lower <= upper");
  model::JointLimits still = good;
  still.velocity_max[6] = 0.0;
  expect_error([&] { (void)robot.with_limits(still); }, "velocity limit > 0");

  model::JointLimits tighter = good;
  tighter.position_upper *= 0.5;
  tighter.position_lower *= 0.5;
  tighter.velocity_max *= 0.5;
  const model::Robot copy = robot.with_limits(tighter);
  EXPECT_EQ(copy.limits().velocity_max, tighter.velocity_max);
  EXPECT_EQ(robot.limits().velocity_max, good.velocity_max);  // the original is unchanged
  EXPECT_EQ(copy.dof(), robot.dof());
  EXPECT_EQ(copy.tip_link(), robot.tip_link());
  // Infinite position limits (continuous joints) are allowed.
  model::JointLimits open = good;
  open.position_lower[0] = -std::numeric_limits<double>::infinity();
  open.position_upper[0] = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW((void)robot.with_limits(open));
}

TEST(Robot, PointOnFrameChecksTheFrame) {
  const model::Robot robot = test::baxter_thesis();
  EXPECT_EQ(robot.point_on_frame("p", 7, Eigen::Vector3d::Zero()).frame, 7);
  expect_error([&] { (void)robot.point_on_frame("p", 8, Eigen::Vector3d::Zero()); }, "expected a frame 0..7");
  expect_error([&] { (void)robot.point_on_frame("p", -1, Eigen::Vector3d::Zero()); }, "got -1");
}

TEST(Robot, JointIndexByName) {
  const model::Robot robot = test::baxter_thesis();
  EXPECT_EQ(robot.joint_index("right_s0"), 0);
  EXPECT_EQ(robot.joint_index("right_w2"), 6);
  EXPECT_EQ(robot.joint_index("right_hand"), -1);  // a fixed joint is folded, not a joint of the chain
  EXPECT_EQ(robot.base_link(), "base");
  EXPECT_EQ(robot.tip_link(), "thesis_end_effector");
}

TEST(Robot, ConstructorRejectsEmptyChainsAndZeroAxes) {
  model::JointLimits none{Eigen::VectorXd(0), Eigen::VectorXd(0), Eigen::VectorXd(0)};
  expect_error(
      [&] {
        model::Robot("r", {}, {{"base", 0, Eigen::Isometry3d::Identity()}}, none, "src");
      },
      "at least one moving joint");
  model::Joint j;
  j.name = "j";
  j.axis_in_joint.setZero();
  model::JointLimits one{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1)};
  expect_error(
      [&] {
        model::Robot("r", {j}, {{"base", 0, Eigen::Isometry3d::Identity()}}, one, "src");
      },
      "non-zero finite joint axis");
}

}  // namespace
}  // namespace holotrack
