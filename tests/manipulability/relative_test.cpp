// Relative manipulability (eq 2.51) with the k-th root and the chain length l_w.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

// A planar arm: revolute joints about z, link i of length lengths[i] along x of the previous frame.
model::Robot planar_arm(const std::vector<double>& lengths) {
  const int n = static_cast<int>(lengths.size());
  std::vector<model::Joint> joints(static_cast<std::size_t>(n));
  std::vector<model::LinkPlacement> links{{"base", 0, Eigen::Isometry3d::Identity()}};
  for (int i = 0; i < n; ++i) {
    auto& j = joints[static_cast<std::size_t>(i)];
    j.name = "j" + std::to_string(i + 1);
    // The mount of joint 1 (0.5 m up) is not part of l_w; joint i+1 sits at the end of link i.
    j.parent_T_joint.translation() =
        i == 0 ? Eigen::Vector3d(0.0, 0.0, 0.5) : Eigen::Vector3d(lengths[static_cast<std::size_t>(i - 1)], 0.0, 0.0);
    links.push_back({"l" + std::to_string(i + 1), i + 1, Eigen::Isometry3d::Identity()});
  }
  links.push_back({"tool", n, Eigen::Isometry3d(Eigen::Translation3d(lengths.back(), 0.0, 0.0))});
  model::JointLimits limits{Eigen::VectorXd::Constant(n, -3.0), Eigen::VectorXd::Constant(n, 3.0),
                            Eigen::VectorXd::Constant(n, 1.0)};
  return model::Robot("planar", joints, links, limits);
}

Eigen::MatrixXd tip_jacobian(const model::Robot& robot, const Eigen::VectorXd& q) {
  kinematics::Workspace ws(robot);
  kinematics::compute_forward(robot, q, ws);
  kinematics::Matrix6X J(6, robot.dof());
  kinematics::point_jacobian(robot, ws, test::tip_point(robot), J);
  return J;
}

TEST(ManipulabilityRelative, PlanarTwoLinkClosedForm) {
  // 2R planar arm: det J_xy = l1 l2 sin q2, so w_n = |l1 l2 sin q2| / (l1 + l2)^2 (k = 2).
  const double l1 = 0.7, l2 = 0.4;
  const auto robot = planar_arm({l1, l2});
  EXPECT_NEAR(manipulability::chain_length_m(robot, test::tip_point(robot)), l1 + l2, 1e-15);
  for (double q2 : {0.3, 1.2, std::numbers::pi / 2, -2.0}) {
    const Eigen::MatrixXd J = tip_jacobian(robot, Eigen::Vector2d(0.9, q2));
    const double wn = manipulability::relative_manipulability(J.topRows(2), l1 + l2);
    EXPECT_NEAR(wn, std::abs(l1 * l2 * std::sin(q2)) / ((l1 + l2) * (l1 + l2)), 1e-15);
  }
  // Best posture, equal links: l^2 / (2l)^2 = 1/4.
  const auto equal = planar_arm({0.5, 0.5});
  EXPECT_NEAR(manipulability::relative_manipulability(
                  tip_jacobian(equal, Eigen::Vector2d(0.0, std::numbers::pi / 2)).topRows(2), 1.0),
              0.25, 1e-15);
}

TEST(ManipulabilityRelative, DimensionlessUnderScalingOfTheArm) {
  // Scaling every length by s scales each position-row singular value by s: det(J J^T)^(1/k) by s^2,
  // l_w^2 by s^2. With the printed n-th root (n = 7 joints, k = 3 rows) w_n would change by s^(6/7 - 2).
  std::mt19937 rng(51);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 4 + trial % 5;
    const auto base = test::random_chain(rng, n, 0.0);  // revolute only: all J position entries are lengths
    std::vector<model::Joint> joints = base.joints();
    for (auto& j : joints) j.parent_T_joint.translation() *= 3.0;
    auto links = base.links();
    links.back().frame_T_link.translation() *= 3.0;
    const model::Robot scaled("scaled", joints, links, base.limits());
    const Eigen::VectorXd q = test::random_configuration(rng, base);
    const double a = manipulability::relative_manipulability(
        tip_jacobian(base, q).topRows(3), manipulability::chain_length_m(base, test::tip_point(base)));
    const double b = manipulability::relative_manipulability(
        tip_jacobian(scaled, q).topRows(3), manipulability::chain_length_m(scaled, test::tip_point(scaled)));
    EXPECT_NEAR(a, b, 1e-12 * a);
    EXPECT_NEAR(manipulability::chain_length_m(scaled, test::tip_point(scaled)),
                3.0 * manipulability::chain_length_m(base, test::tip_point(base)), 1e-12);
    // AM-GM: det(J J^T)^(1/k) <= |J|_F^2 / k = sum_i |J_i|^2 / k <= n l_w^2 / k, since every column
    // of position rows is at most the distance from joint i to the tip, <= l_w.
    EXPECT_LE(a, n / 3.0);
  }
}

TEST(ManipulabilityRelative, BaxterChainLengthAndRange) {
  const auto robot = test::baxter_thesis();
  const auto tip = test::tip_point(robot);
  const double lw = manipulability::chain_length_m(robot, tip);
  double expected = tip.offset_in_frame_m.norm();
  for (int i = 1; i < robot.dof(); ++i) expected += robot.joint(i).parent_T_joint.translation().norm();
  EXPECT_DOUBLE_EQ(lw, expected);
  EXPECT_GT(lw, 0.8);  // Baxter's arm: ~1.1 m from shoulder to tool
  EXPECT_LT(lw, 1.6);
  std::mt19937 rng(52);
  double best = 0.0;
  for (int c = 0; c < 200; ++c) {
    const Eigen::MatrixXd J = tip_jacobian(robot, test::random_configuration(rng, robot));
    const double wn = manipulability::relative_manipulability(J.topRows(3), lw);
    EXPECT_GE(wn, 0.0);
    EXPECT_LE(wn, 7.0 / 3.0);
    best = std::max(best, wn);
  }
  RecordProperty("baxter_chain_length_m", std::to_string(lw));
  RecordProperty("baxter_best_relative_manipulability", std::to_string(best));
  std::printf("baxter l_w = %.4f m, best w_n of 200 draws (position rows) = %.4f\n", lw, best);
}

TEST(ManipulabilityRelative, RejectsBadInputs) {
  const Eigen::MatrixXd J = Eigen::MatrixXd::Random(3, 7);
  EXPECT_THROW(manipulability::relative_manipulability(J, 0.0), Error);
  EXPECT_THROW(manipulability::relative_manipulability(J, std::nan("")), Error);
  EXPECT_THROW(manipulability::relative_manipulability(Eigen::MatrixXd(0, 7), 1.0), Error);
  const auto robot = test::baxter_thesis();
  model::PointOnLink bad;
  bad.frame = robot.dof() + 1;
  EXPECT_THROW(manipulability::chain_length_m(robot, bad), Error);
}

}  // namespace
}  // namespace holotrack
