// The thesis' Baxter model against its own published numbers (Tables 4.2-4.3, eq 4.7).
#include <gtest/gtest.h>

#include <numbers>

#include "holotrack/kinematics/forward.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

TEST(BaxterThesis, Table43StartPositionWithin5mm) {
  const auto robot = test::baxter_thesis();
  kinematics::Workspace ws(robot);
  Eigen::VectorXd q(7);
  q << pi / 6, -pi / 6, pi / 3, pi / 4, -pi / 3, pi / 4, 0.0;  // Table 4.2
  kinematics::compute_forward(robot, q, ws);
  const Eigen::Vector3d p_mm = 1000.0 * kinematics::point_position_m(ws, test::tip_point(robot));
  // Table 4.3 prints whole millimetres, and the tool length is fitted (the thesis gives no figure of it):
  // 5 mm covers both.
  EXPECT_NEAR(p_mm.x(), 1071.0, 5.0);
  EXPECT_NEAR(p_mm.y(), -109.0, 5.0);
  EXPECT_NEAR(p_mm.z(), 326.0, 5.0);
}

TEST(BaxterThesis, FirstJointFrameMatchesEq47) {
  // Eq 4.7: F_1 is rotated by -pi/4 about z and sits at (0.064, -0.259, 0.129) m, printed to 1 mm.
  const auto robot = test::baxter_thesis();
  kinematics::Workspace ws(robot);
  kinematics::compute_forward(robot, Eigen::VectorXd::Zero(7), ws);
  EXPECT_NEAR(ws.base_p_frame_m(0, 1), 0.064, 5e-4);
  EXPECT_NEAR(ws.base_p_frame_m(1, 1), -0.259, 5e-4);
  EXPECT_NEAR(ws.base_p_frame_m(2, 1), 0.129, 1e-3);
  EXPECT_NEAR(std::atan2(ws.base_R_frame[1](1, 0), ws.base_R_frame[1](0, 0)), -pi / 4, 1e-4);
}

TEST(BaxterThesis, Table41LimitsAreLoaded) {
  const auto robot = test::baxter_thesis();
  EXPECT_DOUBLE_EQ(robot.limits().position_lower[0], -2.46);
  EXPECT_DOUBLE_EQ(robot.limits().position_upper[3], 2.62);
  EXPECT_DOUBLE_EQ(robot.limits().velocity_max[0], 2.0);
  EXPECT_DOUBLE_EQ(robot.limits().velocity_max[6], 4.0);
}

}  // namespace
}  // namespace holotrack
