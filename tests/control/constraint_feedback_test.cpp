// ConstraintDrift (control/constraint_feedback.hpp) against an independent integration of its definition,
//   delta' = blkdiag(R_c, R_c) D' (v_d - D V_c),  drift = D blkdiag(R_c', R_c') delta,
// with V_c from the point's body Jacobian, and the closed-form integral of v_d against a fine trapezoid rule.
#include <gtest/gtest.h>

#include <cmath>

#include "holotrack/control/constraint_feedback.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

TEST(ConstraintVelocity, IntegralMatchesTheTrapezoidRule) {
  const task::ConstraintVelocity vd{Eigen::VectorXd::Constant(1, 0.002), Eigen::VectorXd::Constant(1, 0.01), 1.3, 0.4};
  Eigen::VectorXd closed(1), v(1);
  vd.integrate(0.7, 2.9, closed);
  const int n = 200000;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    vd.evaluate(0.7 + 2.2 * k / n, v);
    sum += (k == 0 || k == n ? 0.5 : 1.0) * v[0];
  }
  sum *= 2.2 / n;
  EXPECT_NEAR(closed[0], sum, 1e-12);  // trapezoid error ~ h^2 / 12 * |v''| * 2.2 ~ 1e-13
}

// The drift over 1 s of a constant joint velocity on the thesis elbow constraint (D = x of F4, rotating), with a
// rheonomic v_d: the fine integration is the reference, the sampled ConstraintDrift a second-order approximation.
double drift_error(double sample_s) {
  auto problem = test::thesis_4_5_problem();
  auto& c = problem.constraints.front();
  c.vd = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 0.01), 1.0, 0.0};
  const Eigen::VectorXd theta0 = test::table_4_2_start();
  Eigen::VectorXd u(7);
  u << 0.2, -0.3, 0.25, 0.4, -0.2, 0.3, 0.1;
  const auto& robot = *problem.robot;
  kinematics::Workspace ws(robot);
  kinematics::Matrix6X body(6, 7);
  // Reference: midpoint rule with 20000 sub-steps.
  Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
  const int fine = 20000;
  const double h = 1.0 / fine;
  Eigen::VectorXd vd(1);
  for (int k = 0; k < fine; ++k) {
    const double t = (k + 0.5) * h;
    kinematics::compute_forward(robot, theta0 + t * u, ws);
    kinematics::point_body_jacobian(robot, ws, c.point, body);
    const Eigen::Matrix3d R = kinematics::point_rotation(ws, c.point);
    c.vd.evaluate(t, vd);
    const Eigen::VectorXd local = c.D.transpose() * (vd - c.D * (body * u));
    delta.head<3>() += h * R * local.head<3>();
    delta.tail<3>() += h * R * local.tail<3>();
  }
  kinematics::compute_forward(robot, theta0 + u, ws);
  const Eigen::Matrix3d R1 = kinematics::point_rotation(ws, c.point);
  Eigen::Matrix<double, 6, 1> local;
  local << R1.transpose() * delta.head<3>(), R1.transpose() * delta.tail<3>();
  const double reference = (c.D * local)[0];

  control::ConstraintDrift drift(problem);
  const int samples = static_cast<int>(std::lround(1.0 / sample_s));
  for (int k = 0; k <= samples; ++k) {
    const double t = k * sample_s;
    kinematics::compute_forward(robot, theta0 + t * u, ws);
    drift.update(ws, t);
  }
  EXPECT_GT(std::abs(reference), 1e-3);  // the motion does drift (mm), so the comparison means something
  return std::abs(drift.drift()[0] - reference);
}

TEST(ConstraintDrift, MatchesTheIntegralOfItsDefinitionToSecondOrder) {
  const double coarse = drift_error(0.05), fine = drift_error(0.025);
  EXPECT_LT(coarse, 1e-5);                                 // 10 um over a drift of mm at the thesis' T
  EXPECT_GT(coarse / fine, 3.0) << coarse << " " << fine;  // second order: halving the sample time quarters the error
}

TEST(ConstraintDrift, ResetAndARepeatedTimeStartANewReference) {
  auto problem = test::thesis_4_5_problem();
  control::ConstraintDrift drift(problem);
  kinematics::Workspace ws(*problem.robot);
  Eigen::VectorXd q = test::table_4_2_start();
  kinematics::compute_forward(*problem.robot, q, ws);
  drift.update(ws, 0.0);
  q[1] += 0.05;
  kinematics::compute_forward(*problem.robot, q, ws);
  drift.update(ws, 0.05);
  EXPECT_GT(std::abs(drift.drift()[0]), 1e-4);
  drift.update(ws, 0.05);  // time did not advance: a new run
  EXPECT_EQ(drift.drift()[0], 0.0);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(1);
  drift.add_correction(4.0, out);
  EXPECT_EQ(out[0], 0.0);
}

}  // namespace
}  // namespace holotrack
