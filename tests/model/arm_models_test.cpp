// The shipped URDFs of the Franka Panda, the KUKA LBR iiwa 14 R820 and the UR5e (models/<arm>/) against the makers'
// published tables (typed in support/published_arms.cpp): the Denavit-Hartenberg rows as 4x4 homogeneous products
// written here (no holotrack code), and the position and velocity limits as the tables print them (degrees
// converted there).
//
// Tolerance of the poses: 1e-9 m and 1e-9 per rotation-matrix entry. Both sides multiply at most 8 rigid
// transforms in double for arms of at most 1.3 m reach, so they agree to ~10 eps ~ 1e-15 when the URDF carries the
// table's numbers; 1e-9 leaves a margin of a million over that and still fails a transcription slip by orders of
// magnitude (a digit off in a length is >= 1e-4 m; pi/2 written as 1.5708 tilts the chain by 3.7e-6 rad).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/model/urdf.hpp"
#include "support/models.hpp"
#include "support/published_arms.hpp"

namespace holotrack {
namespace {

using Matrix4 = Eigen::Matrix4d;

constexpr double kPoseTol = 1e-9;  // m and rotation entries (header)

Matrix4 rot_x(double t) {
  Matrix4 m = Matrix4::Identity();
  m(1, 1) = std::cos(t), m(1, 2) = -std::sin(t);
  m(2, 1) = std::sin(t), m(2, 2) = std::cos(t);
  return m;
}

Matrix4 rot_z(double t) {
  Matrix4 m = Matrix4::Identity();
  m(0, 0) = std::cos(t), m(0, 1) = -std::sin(t);
  m(1, 0) = std::sin(t), m(1, 1) = std::cos(t);
  return m;
}

Matrix4 trans_x(double a) {
  Matrix4 m = Matrix4::Identity();
  m(0, 3) = a;
  return m;
}

Matrix4 trans_z(double d) {
  Matrix4 m = Matrix4::Identity();
  m(2, 3) = d;
  return m;
}

using test::Convention;
using test::DhRow;
using test::PublishedArm;

// The pose of every joint's child link and, last, of the tip, from the table alone. Standard DH: link i is the
// DH frame i-1 turned by theta_i and moved d_i along its z (models/<arm>/README.md); modified: Craig's frame i.
std::vector<Matrix4> published_frames(const PublishedArm& arm, const Eigen::VectorXd& q) {
  std::vector<Matrix4> frames;
  Matrix4 T = Matrix4::Identity();
  for (std::size_t i = 0; i < arm.rows.size(); ++i) {
    const DhRow& r = arm.rows[i];
    const double theta = q[static_cast<Eigen::Index>(i)];
    if (arm.convention == Convention::Modified) {
      T = T * rot_x(r.alpha_rad) * trans_x(r.a_m) * rot_z(theta) * trans_z(r.d_m);
      frames.push_back(T);
    } else {
      const Matrix4 link = T * rot_z(theta) * trans_z(r.d_m);
      frames.push_back(link);
      T = link * trans_x(r.a_m) * rot_x(r.alpha_rad);
    }
  }
  frames.push_back(T * trans_z(arm.flange_d_m));
  return frames;
}

model::Robot load(const PublishedArm& arm) {
  return model::load_urdf(test::model_path(arm.urdf), {arm.base_link, arm.tip_link});
}

Eigen::VectorXd vector_of(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// Zero, 50 uniform draws inside the published limits (fixed seed), and four 1 mrad inside the limits: every
// joint at its lower, every joint at its upper, and the two alternations.
std::vector<Eigen::VectorXd> configurations(const PublishedArm& arm) {
  const Eigen::VectorXd lo = vector_of(arm.lower_rad), hi = vector_of(arm.upper_rad);
  const Eigen::Index n = lo.size();
  std::vector<Eigen::VectorXd> out{Eigen::VectorXd::Zero(n)};
  std::mt19937 rng(17);
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q(n);
    for (Eigen::Index i = 0; i < n; ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    out.push_back(q);
  }
  const Eigen::VectorXd near_lo = lo.array() + 1e-3, near_hi = hi.array() - 1e-3;
  Eigen::VectorXd alt1(n), alt2(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    alt1[i] = i % 2 ? near_hi[i] : near_lo[i];
    alt2[i] = i % 2 ? near_lo[i] : near_hi[i];
  }
  out.insert(out.end(), {near_lo, near_hi, alt1, alt2});
  return out;
}

class ArmModels : public ::testing::TestWithParam<PublishedArm (*)()> {};

TEST_P(ArmModels, EveryLinkAndTheFlangeMatchThePublishedTable) {
  const PublishedArm arm = GetParam()();
  const model::Robot robot = load(arm);
  ASSERT_EQ(robot.dof(), static_cast<int>(arm.rows.size())) << arm.urdf;
  std::vector<model::PointOnLink> points;
  for (const auto& link : arm.links) points.push_back(robot.point_on_link(link, link, Eigen::Vector3d::Zero()));
  points.push_back(test::tip_point(robot));
  kinematics::Workspace ws(robot);
  double worst_p = 0.0, worst_R = 0.0, worst_tip_p = 0.0, worst_tip_R = 0.0;
  for (const Eigen::VectorXd& q : configurations(arm)) {
    kinematics::compute_forward(robot, q, ws);
    const std::vector<Matrix4> want = published_frames(arm, q);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Eigen::Isometry3d got = kinematics::point_pose(ws, points[k]);
      const double dp = (got.translation() - want[k].topRightCorner<3, 1>()).cwiseAbs().maxCoeff();
      const double dR = (got.linear() - want[k].topLeftCorner<3, 3>()).cwiseAbs().maxCoeff();
      EXPECT_LE(dp, kPoseTol) << arm.urdf << " " << points[k].name << " at q = " << q.transpose();
      EXPECT_LE(dR, kPoseTol) << arm.urdf << " " << points[k].name << " at q = " << q.transpose();
      worst_p = std::max(worst_p, dp), worst_R = std::max(worst_R, dR);
      if (k + 1 == points.size()) worst_tip_p = std::max(worst_tip_p, dp), worst_tip_R = std::max(worst_tip_R, dR);
    }
  }
  std::cout << "[ max err  ] " << arm.urdf << ": tip " << worst_tip_p << " m, " << worst_tip_R
            << " (rotation entries); every link " << worst_p << " m, " << worst_R << "\n";
}

TEST_P(ArmModels, LimitsAreThePublishedOnes) {
  // The URDFs write each limit as the table prints it (Panda, rad) or as deg x pi/180 to 17 significant
  // digits (iiwa, UR5e): reading it back gives the same double up to an ulp, within EXPECT_DOUBLE_EQ's 4 ulps.
  const PublishedArm arm = GetParam()();
  const model::Robot robot = load(arm);
  ASSERT_EQ(robot.dof(), static_cast<int>(arm.lower_rad.size()));
  for (int i = 0; i < robot.dof(); ++i) {
    EXPECT_DOUBLE_EQ(robot.limits().position_lower[i], arm.lower_rad[static_cast<std::size_t>(i)]) << i;
    EXPECT_DOUBLE_EQ(robot.limits().position_upper[i], arm.upper_rad[static_cast<std::size_t>(i)]) << i;
    EXPECT_DOUBLE_EQ(robot.limits().velocity_max[i], arm.velocity_radps[static_cast<std::size_t>(i)]) << i;
    EXPECT_EQ(robot.joint(i).type, model::JointType::Revolute) << i;
  }
}

TEST_P(ArmModels, TipJacobianIsTheDerivativeOfThePublishedKinematics) {
  // holotrack's tip Jacobian against central differences of the table's FK above (h = 1e-6 rad). Truncation
  // h^2/6 |p'''| <= 1e-12 (|p'''| <= the reach, 1.3 m) and round-off eps |p| / h ~ 3e-10: 1e-8 holds both.
  const PublishedArm arm = GetParam()();
  const model::Robot robot = load(arm);
  const model::PointOnLink tip = test::tip_point(robot);
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X J(6, robot.dof());
  constexpr double h = 1e-6;
  double worst = 0.0;
  for (const Eigen::VectorXd& q : configurations(arm)) {
    kinematics::compute_forward(robot, q, ws);
    kinematics::point_jacobian(robot, ws, tip, J);
    const Eigen::Matrix3d R = published_frames(arm, q).back().topLeftCorner<3, 3>();
    for (int i = 0; i < robot.dof(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h, qm[i] -= h;
      const Matrix4 Tp = published_frames(arm, qp).back(), Tm = published_frames(arm, qm).back();
      const Eigen::Vector3d v = (Tp - Tm).topRightCorner<3, 1>() / (2 * h);
      // omega^ = R' R^T, R' by the same central difference.
      const Eigen::Matrix3d W = (Tp - Tm).topLeftCorner<3, 3>() / (2 * h) * R.transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      const double err =
          std::max((J.col(i).head<3>() - v).cwiseAbs().maxCoeff(), (J.col(i).tail<3>() - w).cwiseAbs().maxCoeff());
      EXPECT_LE(err, 1e-8) << arm.urdf << " column " << i << " at q = " << q.transpose();
      worst = std::max(worst, err);
    }
  }
  std::cout << "[ max err  ] " << arm.urdf << ": tip Jacobian vs differences " << worst << "\n";
}

INSTANTIATE_TEST_SUITE_P(Published, ArmModels, ::testing::Values(&test::panda, &test::iiwa14, &test::ur5e),
                         [](const auto& param_info) { return param_info.param().label; });

}  // namespace
}  // namespace holotrack
