// Full pose tracking (position and Z-Y-X RPY): the SQP's orientation equalities against central differences,
// the orientation reference, and one step of each method meeting the 6-row task.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "holotrack/control/kinematic_control.hpp"
#include "holotrack/control/orientation_reference.hpp"
#include "holotrack/control/qp_control.hpp"
#include "holotrack/control/sqp_control.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

task::TrackingProblem full_pose_problem(bool with_constraint) {
  auto p = test::thesis_4_5_problem(0.05, with_constraint);
  p.position_only = false;
  // roll and yaw sinusoids about the start orientation (the example's path)
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, test::table_4_2_start(), ws);
  const Eigen::Vector3d rpy0 = kinematics::rpy_from_rotation(kinematics::point_rotation(ws, p.tip));
  std::array<std::vector<task::SinusoidTerm>, 3> terms;
  terms[0].push_back({0.1, 2 * pi / 20, 0.0});
  terms[2].push_back({0.15, 2 * pi / 10, 0.0});
  p.orientation_rpy = std::make_shared<task::SinusoidTrajectory>(rpy0, Eigen::Vector3d::Zero(), terms);
  return p;
}

TEST(OrientationReference, RotationAngleMatchesAngleAxis) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-pi, pi), half(-pi / 2, pi / 2);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d a(angle(rng), half(rng), angle(rng)), b(angle(rng), half(rng), angle(rng));
    const Eigen::Matrix3d Ra =
        (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Matrix3d Rb =
        (Eigen::AngleAxisd(b.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(b.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(b.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    EXPECT_NEAR(control::rotation_angle_between(a, b), Eigen::AngleAxisd(Ra.transpose() * Rb).angle(), 1e-9);
  }
  // Small angles stay accurate (acos of the trace would lose them below ~1e-8 rad).
  EXPECT_NEAR(control::rotation_angle_between({0, 0, 0}, {1e-10, 0, 0}), 1e-10, 1e-18);
  EXPECT_NEAR(control::wrap_angle(3 * pi / 2), -pi / 2, 1e-15);
}

TEST(OrientationReference, HoldsTheFirstOrientationUntilReset) {
  auto p = test::thesis_4_5_problem(0.05, false);
  p.position_only = false;
  control::OrientationReference ref(p);
  Eigen::Vector3d rpy, rate;
  ref.desired(0.0, {0.1, 0.2, 0.3}, rpy, rate);
  ref.desired(1.0, {0.5, 0.5, 0.5}, rpy, rate);
  EXPECT_EQ(rpy, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(rate, Eigen::Vector3d::Zero());
  ref.reset();
  ref.desired(2.0, {0.5, 0.5, 0.5}, rpy, rate);
  EXPECT_EQ(rpy, Eigen::Vector3d(0.5, 0.5, 0.5));
}

// The 6 tracking equalities and their Jacobian -T blkdiag(I, E^-1) J against central differences of c(u).
TEST(FullPose, SqpEqualityJacobianMatchesCentralDifferences) {
  for (const bool with_constraint : {false, true}) {
    const auto p = full_pose_problem(with_constraint);
    control::SqpSettings settings;
    settings.alpha = 0.9;
    control::HorizonProblem nlp(p, settings);
    ASSERT_EQ(nlp.equalities(), 6 + (with_constraint ? 1 : 0));
    std::mt19937 rng(8);
    const int n = 7, m = nlp.equalities();
    Eigen::VectorXd lower(n), upper(n), grad(n), c(m), gp(n), cp(m), gm(n), cm(m);
    Eigen::MatrixXd jac(m, n), jp(m, n), jm(m, n);
    int checked = 0;
    for (int trial = 0; trial < test::scaled_count(100); ++trial) {
      const Eigen::VectorXd theta = test::random_configuration(rng, *p.robot);
      kinematics::Workspace ws(*p.robot);
      kinematics::compute_forward(*p.robot, theta, ws);
      // E(phi) is singular at pitch = +-pi/2; the analytic derivative is checked away from it (|pitch| <= 1.4 rad).
      if (std::abs(kinematics::rpy_from_rotation(kinematics::point_rotation(ws, p.tip)).y()) > 1.4) continue;
      ++checked;
      nlp.set_step(theta, 0.37 * trial, Eigen::VectorXd::Zero(n), lower, upper);
      const Eigen::VectorXd u = 0.3 * Eigen::VectorXd::Random(n);
      nlp.evaluate(u, grad, c, jac);
      // h = 1e-6 as in sqp_test: truncation ~h^2 T^3 |d3 c| ~ 1e-16, roundoff ~eps / h ~ 1e-10 on entries ~T.
      const double h = 1e-6;
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd up = u, um = u;
        up[j] += h;
        um[j] -= h;
        nlp.evaluate(up, gp, cp, jp);
        nlp.evaluate(um, gm, cm, jm);
        Eigen::VectorXd fd = (cp - cm) / (2 * h);
        for (int r = 3; r < 6; ++r)  // wrapped rows: a jump of 2 pi between the two sides is not a derivative
          if (std::abs(cp[r] - cm[r]) > pi) fd[r] = jac(r, j);
        EXPECT_LT((jac.col(j) - fd).lpNorm<Eigen::Infinity>(), 1e-8 + 1e-6 * jac.cwiseAbs().maxCoeff())
            << "dc/du_" << j + 1 << " constraint " << with_constraint;
        EXPECT_NEAR(grad[j], (nlp.evaluate(up, gp, cp, jp) - nlp.evaluate(um, gm, cm, jm)) / (2 * h),
                    1e-9 + 1e-6 * grad.cwiseAbs().maxCoeff());
      }
    }
    EXPECT_GT(checked, test::scaled_count(100) / 2);
  }
}

// One step of each method from the start: the 6-row task is met (KC, QP at the algorithm level: J_Ae u = u_p;
// SQP at the end of the period: pose of theta + u T equals the desired pose at t + T).
TEST(FullPose, EveryMethodMeetsTheSixRowTask) {
  const auto p = full_pose_problem(false);
  const Eigen::VectorXd theta = test::table_4_2_start();
  control::Command cmd(7);
  control::KcSettings kc;
  kc.kp_per_s = Eigen::VectorXd::Constant(6, 3.0);
  control::KinematicControl kcc(p, kc);
  kcc.step(theta, 1.0, Eigen::VectorXd::Zero(7), cmd);
  EXPECT_EQ(cmd.info.status, control::StepStatus::Solved);
  EXPECT_LT(cmd.info.tracking_residual_m, 1e-10);
  control::QpControl qp(p, control::QpSettings{});
  qp.step(theta, 1.0, Eigen::VectorXd::Zero(7), cmd);
  EXPECT_EQ(cmd.info.status, control::StepStatus::Solved);
  EXPECT_LT(cmd.info.tracking_residual_m, 1e-9);
  control::SqpSettings s;
  s.epsilon_radps = 1.0;
  control::SqpController sqp(p, s);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(7);
  sqp.step(theta, 0.0, u, cmd);
  EXPECT_EQ(cmd.info.status, control::StepStatus::Solved);
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, theta + p.period_s * cmd.u, ws);
  Eigen::Vector3d rpy_d, rate;
  p.orientation_rpy->evaluate(p.period_s, rpy_d, rate);
  const Eigen::Vector3d rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(ws, p.tip));
  EXPECT_LT(control::rotation_angle_between(rpy_d, rpy), 1e-9);
  EXPECT_LT((kinematics::point_position_m(ws, p.tip) - p.trajectory->position_m(p.period_s)).norm(), 1e-9);
}

}  // namespace
}  // namespace holotrack
