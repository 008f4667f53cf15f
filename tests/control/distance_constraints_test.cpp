// control::DistanceConstraints: the gradient rows against central differences of the distances in theta, and the
// velocity-damper sides against their formula.
#include <gtest/gtest.h>

#include <random>

#include "holotrack/control/distance_constraints.hpp"
#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

task::TrackingProblem problem_with_obstacles() {
  auto p = test::thesis_4_5_problem(0.05, false);
  auto& set = p.obstacles;
  set.obstacles.push_back({"ball", geometry::Sphere{Eigen::Vector3d(0.9, -0.2, 0.4), 0.05}});
  set.obstacles.push_back(
      {"post", geometry::Capsule{Eigen::Vector3d(0.7, 0.3, -0.2), Eigen::Vector3d(0.7, 0.3, 0.6), 0.04}});
  set.obstacles.push_back({"table", geometry::Plane{Eigen::Vector3d::UnitZ(), -0.3}});
  set.bodies.push_back({"tool", p.tip, p.tip, 0.02});
  set.bodies.push_back({"forearm", p.robot->point_on_frame("f5", 5, Eigen::Vector3d::Zero()), p.tip, 0.04});
  return p;
}

TEST(DistanceConstraints, RowsAreTheDistanceGradients) {
  const auto p = problem_with_obstacles();
  control::DistanceConstraints dc(p);
  ASSERT_EQ(dc.pairs(), 6);
  kinematics::Workspace ws(*p.robot), wp(*p.robot), wm(*p.robot);
  control::DistanceConstraints plus(p), minus(p);
  std::mt19937 rng(11);
  const double h = 1e-7;
  int checked = 0;
  for (int trial = 0; trial < test::scaled_count(100); ++trial) {
    const Eigen::VectorXd theta = test::random_configuration(rng, *p.robot);
    kinematics::compute_forward(*p.robot, theta, ws);
    dc.compute(ws, true);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd tp = theta, tm = theta;
      tp[j] += h;
      tm[j] -= h;
      kinematics::compute_forward(*p.robot, tp, wp);
      kinematics::compute_forward(*p.robot, tm, wm);
      plus.compute(wp, false);
      minus.compute(wm, false);
      for (int k = 0; k < dc.pairs(); ++k) {
        // one-sided slopes differ where the nearest point switches (a kink): skip those rare samples
        const double right = (plus.distances()[k] - dc.distances()[k]) / h,
                     left = (dc.distances()[k] - minus.distances()[k]) / h;
        if (std::abs(right - left) > 1e-5) continue;
        // central differences with h = 1e-7 rad: truncation ~h^2 ~ 1e-14, roundoff ~eps / h ~ 2e-9 (m/rad)
        EXPECT_NEAR(dc.rows()(k, j), (plus.distances()[k] - minus.distances()[k]) / (2 * h), 1e-6)
            << "pair " << k << " joint " << j;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 3000);
}

TEST(DistanceConstraints, DamperSidesFollowTheFormula) {
  auto p = problem_with_obstacles();
  p.obstacles.min_distance_m = 0.01;
  p.obstacles.influence_distance_m = 0.11;
  p.obstacles.damper_speed_mps = 0.2;
  control::DistanceConstraints dc(p);
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, test::table_4_2_start(), ws);
  dc.compute(ws, true);
  Eigen::VectorXd lower(dc.pairs());
  dc.damper_lower_bounds(lower);
  for (int k = 0; k < dc.pairs(); ++k) {
    const double d = dc.distances()[k];
    if (d < 0.11)
      EXPECT_DOUBLE_EQ(lower[k], -0.2 * (d - 0.01) / 0.1);
    else
      EXPECT_EQ(lower[k], -INFINITY);
  }
}

// The SQP's inequalities h = d(theta + uT) - d_s and their Jacobian T G(theta + uT) against central differences in u.
TEST(DistanceConstraints, SqpInequalityJacobianMatchesCentralDifferences) {
  const auto p = problem_with_obstacles();
  control::SqpSettings settings;
  control::HorizonProblem nlp(p, settings);
  ASSERT_EQ(nlp.inequalities(), 6);
  std::mt19937 rng(12);
  Eigen::VectorXd lower(7), upper(7), h(6), hp(6), hm(6);
  Eigen::MatrixXd jac(6, 7), jp(6, 7), jm(6, 7);
  const double h_step = 1e-6;
  int checked = 0;
  for (int trial = 0; trial < test::scaled_count(50); ++trial) {
    nlp.set_step(test::random_configuration(rng, *p.robot), 0.1 * trial, Eigen::VectorXd::Zero(7), lower, upper);
    const Eigen::VectorXd u = Eigen::VectorXd::Random(7);
    nlp.evaluate_inequalities(u, h, jac);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd up = u, um = u;
      up[j] += h_step;
      um[j] -= h_step;
      nlp.evaluate_inequalities(up, hp, jp);
      nlp.evaluate_inequalities(um, hm, jm);
      for (int k = 0; k < 6; ++k) {
        if (std::abs((hp[k] - h[k]) - (h[k] - hm[k])) > 1e-5 * h_step) continue;  // a kink (nearest point switching)
        // u enters through theta + uT (T = 0.05): entries ~T, roundoff ~eps / h ~ 2e-10
        EXPECT_NEAR(jac(k, j), (hp[k] - hm[k]) / (2 * h_step), 1e-8) << "pair " << k << " joint " << j;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1500);
}

}  // namespace
}  // namespace holotrack
