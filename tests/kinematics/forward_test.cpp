// compute_forward's special cases against plain formulas: the fast sin/cos of joint angles, rotations about
// canonical axes (+-x, +-y, +-z, handled without Rodrigues) and arbitrary axes, prismatic joints.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>

#include "holotrack/kinematics/forward.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

model::Robot one_joint(const Eigen::Vector3d& axis, model::JointType type = model::JointType::Revolute,
                       const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity()) {
  model::Joint j;
  j.name = "j";
  j.type = type;
  j.axis_in_joint = axis;
  j.parent_T_joint = origin;
  const double inf = std::numeric_limits<double>::infinity();
  model::JointLimits limits{Eigen::VectorXd::Constant(1, -inf), Eigen::VectorXd::Constant(1, inf),
                            Eigen::VectorXd::Ones(1)};
  return model::Robot("one", {j},
                      {{"base", 0, Eigen::Isometry3d::Identity()}, {"tip", 1, Eigen::Isometry3d::Identity()}}, limits,
                      "test");
}

double ulps(double a, double b) {
  if (a == b) return 0.0;
  return std::abs(a - b) / std::abs(std::nextafter(b, INFINITY) - b);
}

// The rotation about z is [c -s 0; s c 0; 0 0 1]: its entries are the sin/cos compute_forward used.
TEST(Forward, SinCosOfJointAnglesMatchLibm) {
  const model::Robot robot = one_joint(Eigen::Vector3d::UnitZ());
  kinematics::Workspace ws(robot);
  Eigen::VectorXd q(1);
  std::mt19937_64 rng(9);
  double worst_ulp = 0.0, worst_abs = 0.0;
  auto check = [&](double x) {
    q[0] = x;
    kinematics::compute_forward(robot, q, ws);
    const Eigen::Matrix3d& r = ws.base_R_frame[1];
    const double c = std::cos(x), s = std::sin(x);
    worst_ulp = std::max({worst_ulp, ulps(r(0, 0), c), ulps(r(1, 0), s)});
    worst_abs = std::max({worst_abs, std::abs(r(0, 0) - c), std::abs(r(1, 0) - s)});
    ASSERT_LE(std::abs(r(0, 0) - c), 2.3e-16) << x;
    ASSERT_LE(std::abs(r(1, 0) - s), 2.3e-16) << x;
    ASSERT_EQ(r(0, 1), -r(1, 0));
    ASSERT_EQ(r(1, 1), r(0, 0));
    ASSERT_EQ(r(2, 2), 1.0);
  };
  for (const double range : {1e-3, 1.0, 3.2, 10.0, 1e3, 1e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int k = 0; k < test::scaled_count(20000); ++k) check(u(rng));
  }
  // Multiples of pi/4 (quadrant boundaries), tiny and subnormal angles.
  for (int k = -400; k <= 400; ++k) {
    const double x = k * std::numbers::pi / 4;
    check(x);
    check(std::nextafter(x, INFINITY));
    check(std::nextafter(x, -INFINITY));
  }
  for (const double x : {0.0, -0.0, 1e-300, -1e-300, 4.9e-324, 1e-8}) check(x);
  std::cout << "[ max err  ] joint-angle sin/cos vs libm over |q| <= 1e5: " << worst_ulp << " ulp, " << worst_abs
            << " absolute\n";
  EXPECT_LE(worst_ulp, 2.0);
  // Beyond 1e5 rad, and for non-finite angles, std::sin / std::cos are used as they are.
  for (const double x : {1e5 + 1.0, -3e7, 1e300}) {
    q[0] = x;
    kinematics::compute_forward(robot, q, ws);
    EXPECT_EQ(ws.base_R_frame[1](0, 0), std::cos(x));
    EXPECT_EQ(ws.base_R_frame[1](1, 0), std::sin(x));
  }
  for (const double x : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    q[0] = x;
    kinematics::compute_forward(robot, q, ws);
    EXPECT_TRUE(std::isnan(ws.base_R_frame[1](0, 0)));
  }
}

// Every canonical axis (either sign) and arbitrary axes, after a random fixed origin and a random parent pose:
// R_child = R_parent A e^{[a]x q}, with the rotation from Eigen::AngleAxisd.
TEST(Forward, RotationsAboutCanonicalAndArbitraryAxes) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-1.0, 1.0), angle(-4.0, 4.0);
  std::vector<Eigen::Vector3d> axes;
  for (int k = 0; k < 3; ++k) axes.push_back(Eigen::Vector3d::Unit(k)), axes.push_back(-Eigen::Vector3d::Unit(k));
  axes.push_back(Eigen::Vector3d(1, 2, 3).normalized());
  axes.push_back(Eigen::Vector3d(0, 1, 1).normalized());
  double worst = 0.0;
  for (const auto& axis : axes) {
    for (int k = 0; k < 200; ++k) {
      // Two joints: a first one to put F_1 in a random pose, then the joint under test.
      Eigen::Isometry3d a1 = Eigen::Isometry3d::Identity(), a2 = Eigen::Isometry3d::Identity();
      a1.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
      a1.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
      a2.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
      a2.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
      model::Joint j1{"j1", model::JointType::Revolute, a1, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()};
      for (const auto type : {model::JointType::Revolute, model::JointType::Prismatic}) {
        model::Joint j2{"j2", type, a2, axis};
        model::JointLimits limits{Eigen::Vector2d(-5, -5), Eigen::Vector2d(5, 5), Eigen::Vector2d(1, 1)};
        const model::Robot robot("two", {j1, j2}, {{"base", 0, Eigen::Isometry3d::Identity()}}, limits, "test");
        kinematics::Workspace ws(robot);
        const Eigen::Vector2d q(angle(rng), angle(rng));
        kinematics::compute_forward(robot, q, ws);
        Eigen::Isometry3d t1 = a1 * Eigen::AngleAxisd(q[0], j1.axis_in_joint);
        Eigen::Isometry3d t2 = t1 * a2;
        const Eigen::Vector3d z = t2.linear() * axis;
        if (type == model::JointType::Revolute) {
          t2 = t2 * Eigen::AngleAxisd(q[1], axis);
        } else {
          t2.translation() += z * q[1];
        }
        const double err = std::max({(ws.base_R_frame[2] - t2.linear()).cwiseAbs().maxCoeff(),
                                     (ws.base_p_frame_m.col(2) - t2.translation()).cwiseAbs().maxCoeff(),
                                     (ws.base_axis.col(1) - z).cwiseAbs().maxCoeff(),
                                     (ws.base_R_frame[1] - t1.linear()).cwiseAbs().maxCoeff()});
        worst = std::max(worst, err);
        ASSERT_LT(err, 1e-14) << "axis " << axis.transpose() << " type " << model::to_string(type);
      }
    }
  }
  std::cout << "[ max err  ] compute_forward vs Eigen::AngleAxisd, canonical and arbitrary axes: " << worst << "\n";
}

TEST(Forward, WorkspaceRecordsTheConfiguration) {
  const model::Robot robot = test::baxter_thesis();
  kinematics::Workspace ws(robot);
  EXPECT_FALSE(ws.forward_valid);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, -0.5, 0.5);
  kinematics::compute_forward(robot, q, ws);
  EXPECT_TRUE(ws.forward_valid);
  EXPECT_EQ(ws.q, q);
  EXPECT_TRUE(ws.base_R_frame[0].isIdentity(0.0));
  EXPECT_TRUE(ws.base_p_frame_m.col(0).isZero(0.0));
  for (int f = 1; f <= 7; ++f) {
    const Eigen::Matrix3d& r = ws.base_R_frame[static_cast<std::size_t>(f)];
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
}

}  // namespace
}  // namespace holotrack
