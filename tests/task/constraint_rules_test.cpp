// The feasibility rules of thesis 2.5 on a constraint, checked by task::constraint_problem on their own (the
// scenario tests reach them through files): m >= 6 and m >= b are refused with the thesis' reason and the field
// that breaks them, a valid one passes.
#include <gtest/gtest.h>

#include <cmath>

#include "holotrack/task/problem_rules.hpp"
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

// "<path>: <message>", the path spelled member[index] (0-based); empty when the constraint is valid.
std::string message_of(const task::HolonomicConstraint& c, bool position_only) {
  const auto problem = task::constraint_problem(c, position_only);
  if (!problem) return "";
  std::string path;
  for (const auto& step : problem->path) {
    if (!path.empty()) path += '.';
    path += step.member;
    if (step.index >= 0) path += '[' + std::to_string(step.index) + ']';
  }
  return path + ": " + problem->message;
}

TEST(ConstraintRules, SixRowsLeaveNoMotionAndAreRefused) {
  std::mt19937 rng(3);
  const model::Robot robot = test::random_chain(rng, 8);
  // m = 6 on frame 8 (m < b holds): every direction of the point fixed, refused as m < 6 (thesis 2.5).
  const std::string six = message_of(constraint_on(robot, 8, Eigen::MatrixXd::Identity(6, 6)), false);
  EXPECT_EQ(six.rfind("D: expected m < 6", 0), 0u) << six;
  // m = 3 on frame 3: m >= b.
  Eigen::MatrixXd three = Eigen::MatrixXd::Zero(3, 6);
  three.leftCols<3>().setIdentity();
  const std::string mb = message_of(constraint_on(robot, 3, three), true);
  EXPECT_EQ(mb.rfind("point: expected m < b", 0), 0u) << mb;  // the point's frame b is what leaves no freedom
  // m = 3 on frame 4 is valid.
  EXPECT_EQ(message_of(constraint_on(robot, 4, three), true), "");
}

// Each row rule names its row: the second row, of norm 2, a mixed row and a rotation row in a position task.
TEST(ConstraintRules, RowRulesNameTheRow) {
  std::mt19937 rng(5);
  const model::Robot robot = test::random_chain(rng, 7);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(2, 6);
  D(0, 0) = 1.0;
  D(1, 1) = 2.0;
  EXPECT_EQ(message_of(constraint_on(robot, 5, D), true).rfind("D[1]: expected a unit row", 0), 0u);
  D(1, 1) = std::sqrt(0.5), D(1, 4) = std::sqrt(0.5);  // unit, but half displacement, half rotation
  EXPECT_EQ(message_of(constraint_on(robot, 5, D), true).rfind("D[1]: a row is either a displacement", 0), 0u);
  D.row(1).setZero(), D(1, 4) = 1.0;
  EXPECT_EQ(message_of(constraint_on(robot, 5, D), true).rfind("D[1]: rotation row in a position-only task", 0), 0u);
  EXPECT_EQ(message_of(constraint_on(robot, 5, D), false), "");  // the same rows in a full-pose task
  D.row(1) = D.row(0);
  EXPECT_EQ(message_of(constraint_on(robot, 5, D), false), "D: rows are linearly dependent");
  auto c = constraint_on(robot, 5, D.topRows(1));
  c.vd.offset = Eigen::VectorXd::Zero(2);  // two values for one row
  EXPECT_EQ(message_of(c, false), "vd: expected 1 values (one per row of D)");
}

}  // namespace
}  // namespace holotrack
