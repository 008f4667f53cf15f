// The feasibility rules of thesis 2.5 on a constraint, checked by task::validate on their own (the scenario
// tests reach them through files): m >= 6 and m >= b are refused with the thesis' reason, a valid one passes.
#include <gtest/gtest.h>

#include "holotrack/error.hpp"
#include "holotrack/task/constraint.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

task::HolonomicConstraint constraint_on(const model::Robot& robot, int frame, const Eigen::MatrixXd& D) {
  task::HolonomicConstraint c;
  c.name = "c";
  c.point = robot.point_on_frame("c", frame, Eigen::Vector3d::Zero());
  c.D = D;
  c.vd = task::ConstraintVelocity::zero(static_cast<int>(D.rows()));
  return c;
}

std::string message_of(const task::HolonomicConstraint& c, bool position_only) {
  try {
    task::validate(c, position_only, "rules");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ConstraintRules, SixRowsLeaveNoMotionAndAreRefused) {
  std::mt19937 rng(3);
  const model::Robot robot = test::random_chain(rng, 8);
  // m = 6 on frame 8 (m < b holds): every direction of the point fixed, refused as m < 6 (thesis 2.5).
  const std::string six = message_of(constraint_on(robot, 8, Eigen::MatrixXd::Identity(6, 6)), false);
  EXPECT_NE(six.find("expected m < 6"), std::string::npos) << six;
  // m = 3 on frame 3: m >= b.
  Eigen::MatrixXd three = Eigen::MatrixXd::Zero(3, 6);
  three.leftCols<3>().setIdentity();
  const std::string mb = message_of(constraint_on(robot, 3, three), true);
  EXPECT_NE(mb.find("expected m < b"), std::string::npos) << mb;
  // m = 3 on frame 4 is valid.
  EXPECT_EQ(message_of(constraint_on(robot, 4, three), true), "");
}

}  // namespace
}  // namespace holotrack
