// The plant's own arm (link-length and zero-offset errors, sim/arm_errors.hpp): the drawn errors against their
// stated distribution, the perturbed chain against the model composed by hand, the closed loop's logged tip and
// drift against the perturbed arm's forward kinematics written out here, and the controller's side (its commands)
// against a run on the model's arm.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "holotrack/control/constraint_feedback.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/sim/arm_errors.hpp"
#include "holotrack/sim/run.hpp"
#include "support/allocation_counter.hpp"
#include "support/cli_process.hpp"
#include "support/models.hpp"
#include "support/thesis_scenario.hpp"

namespace holotrack {
namespace {

// Base -> frame F_n by composing each joint's fixed transform and its rotation about its axis (eq 2.8 form, no
// shared code with kinematics::compute_forward), then the point's offset in F_frame.
Eigen::Vector3d tip_by_hand(const model::Robot& robot, const model::PointOnLink& point, const Eigen::VectorXd& q) {
  Eigen::Isometry3d base_T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < point.frame; ++i)
    base_T = base_T * robot.joint(i).parent_T_joint * Eigen::AngleAxisd(q[i], robot.joint(i).axis_in_joint);
  return base_T * point.offset_in_frame_m;
}

// Thesis 4.5 (eq 4.9 under the elbow plane) for `duration` s with one block, on the plant lines given.
io::Scenario scenario(const std::string& plant, const std::string& method, const std::string& duration = "4") {
  test::TempDirectory dir;
  return io::load_scenario(dir.write(
      "s.yaml", test::thesis_4_5_scenario_head("arm", duration, true) + "plant:\n" + plant + "methods:\n" + method));
}

const std::string kKc = "  - name: kc\n    type: kc\n    k_b: 5\n    k_r: 10\n";
const std::string kImperfect =
    "  type: kinematic\n  latency_s: 0.02\n  encoder_resolution_rad: 3.835e-4\n  position_disturbance_mm: 5\n"
    "  seed: 7\n";

TEST(ArmErrors, JointOriginErrorsHaveTheStatedSpread) {
  // Over 400 seeds x 7 joints x 3 axes = 8400 draws of N(0, s^2): the sample mean is within 4 standard errors
  // (4 s / sqrt(8400) = 0.044 s) of 0 and the sample std within 4 of its standard errors (sqrt(1 / (2 N)) = 0.0077
  // relative: 0.031) of s; a wrong scale, a uniform draw or a shared draw per joint fails. The rotations are the
  // model's bit for bit.
  const model::Robot model = test::baxter_thesis();
  const double s = 0.001;
  double sum = 0, sum_sq = 0;
  int count = 0;
  for (unsigned seed = 1; seed <= 400; ++seed) {
    const model::Robot arm = sim::perturbed_arm(model, {s, 0.0, seed});
    for (int i = 0; i < model.dof(); ++i) {
      EXPECT_TRUE(arm.joint(i).parent_T_joint.linear() == model.joint(i).parent_T_joint.linear());
      EXPECT_TRUE(arm.joint(i).axis_in_joint == model.joint(i).axis_in_joint);
      const Eigen::Vector3d d = arm.joint(i).parent_T_joint.translation() - model.joint(i).parent_T_joint.translation();
      for (int k = 0; k < 3; ++k, ++count) {
        sum += d[k];
        sum_sq += d[k] * d[k];
      }
    }
  }
  const double mean = sum / count, std = std::sqrt((sum_sq - count * mean * mean) / (count - 1));
  EXPECT_LT(std::abs(mean), 0.044 * s);
  EXPECT_NEAR(std, s, 0.031 * s);
}

TEST(ArmErrors, ZeroOffsetsTurnEachJoint) {
  // With zero-offset errors only, the arm at q is the model at q + delta (delta_i the rotation of the perturbed
  // origin about joint i's axis): same tip by hand to 1e-12 m (a metre-sized chain of 7 products of rotations,
  // ~1e-15 each). The deltas' sample std over 300 seeds x 7 joints (2100 draws) is within 4 standard errors
  // (4 sqrt(1 / (2 N)) = 0.062 relative) of the setting.
  const model::Robot model = test::baxter_thesis();
  const model::PointOnLink tip = test::tip_point(model);
  const double s = 0.002;
  double sum_sq = 0;
  int count = 0;
  Eigen::VectorXd q(7);
  q << 0.5, -0.4, 1.0, 0.8, -1.0, 0.7, 0.3;
  for (unsigned seed = 1; seed <= 300; ++seed) {
    const model::Robot arm = sim::perturbed_arm(model, {0.0, s, seed});
    Eigen::VectorXd shifted = q;
    for (int i = 0; i < model.dof(); ++i) {
      EXPECT_TRUE(arm.joint(i).parent_T_joint.translation() == model.joint(i).parent_T_joint.translation());
      const Eigen::AngleAxisd turn(model.joint(i).parent_T_joint.linear().transpose() *
                                   arm.joint(i).parent_T_joint.linear());
      const double delta = turn.angle() * (turn.axis().dot(model.joint(i).axis_in_joint) > 0 ? 1.0 : -1.0);
      EXPECT_LT((turn.axis().cwiseAbs() - model.joint(i).axis_in_joint.cwiseAbs()).norm(), 1e-6) << "about its axis";
      shifted[i] += delta;
      sum_sq += delta * delta;
      ++count;
    }
    EXPECT_LT((tip_by_hand(arm, tip, q) - tip_by_hand(model, tip, shifted)).norm(), 1e-12);
  }
  EXPECT_NEAR(std::sqrt(sum_sq / count), s, 0.062 * s);
}

TEST(ArmErrors, TheSeedDrawsTheArm) {
  const io::Scenario sc = scenario(kImperfect + "  link_error_mm: 1\n  joint_offset_deg: 0.05\n", kKc, "1");
  const auto same = [](const model::Robot& a, const model::Robot& b) {
    for (int i = 0; i < a.dof(); ++i)
      if (!(a.joint(i).parent_T_joint.matrix() == b.joint(i).parent_T_joint.matrix())) return false;
    return true;
  };
  const auto a = sim::make_plant(sc.plant, *sc.problem.robot, 0.05),
             b = sim::make_plant(sc.plant, *sc.problem.robot, 0.05);
  ASSERT_TRUE(a->arm() && b->arm());
  EXPECT_TRUE(same(*a->arm(), *b->arm()));  // same seed: the same arm
  EXPECT_FALSE(same(*a->arm(), *sc.problem.robot));
  io::PlantSpec other = sc.plant;
  other.seed = 8;
  EXPECT_FALSE(same(*a->arm(), *sim::make_plant(other, *sc.problem.robot, 0.05)->arm()));  // another seed: another
  io::PlantSpec none = sc.plant;
  none.link_error_m = none.joint_offset_rad = 0.0;
  EXPECT_EQ(sim::make_plant(none, *sc.problem.robot, 0.05)->arm(), nullptr);  // 0: the model is the arm
}

TEST(ArmErrors, TheLogIsOfThePlantsArm) {
  // On the kinematic plant with latency, encoders and the accuracy offset: every row's logged tip minus its offset
  // is the perturbed arm's tip at the logged true angles composed by hand (1e-12 m: rounding of 7 products), and
  // not the model's (off by more than 0.5 mm); the logged drift is a ConstraintDrift of the arm's problem fed the
  // logged true angles (the same arithmetic, so bit for bit).
  const io::Scenario sc = scenario(kImperfect + "  link_error_mm: 1\n  joint_offset_deg: 0.05\n", kKc);
  const auto plant = sim::make_plant(sc.plant, *sc.problem.robot, sc.problem.period_s);
  const model::Robot& arm = *plant->arm();
  const sim::Log log = sim::run(sc, sc.methods.front(), sim::default_controller_factory());
  task::TrackingProblem arm_problem = sc.problem;
  arm_problem.robot = plant->arm();
  control::ConstraintDrift drift(arm_problem);
  kinematics::Workspace kin(arm);
  double least_model_gap_m = INFINITY;
  for (int k = 0; k < log.rows(); ++k) {
    const Eigen::VectorXd q = log.theta_rad.col(k);
    const Eigen::Vector3d tip = log.pe_m.col(k) - log.d_m.col(k);
    EXPECT_LT((tip - tip_by_hand(arm, sc.problem.tip, q)).norm(), 1e-12) << "row " << k;
    least_model_gap_m = std::min(least_model_gap_m, (tip - tip_by_hand(*sc.problem.robot, sc.problem.tip, q)).norm());
    kinematics::compute_forward(arm, q, kin);
    drift.update(kin, log.t_s[k]);
    EXPECT_TRUE(drift.drift() == log.drift.col(k)) << "row " << k;
  }
  EXPECT_GT(least_model_gap_m, 5e-4);
}

TEST(ArmErrors, TheControllerKeepsTheModel) {
  // On the ideal plant (measured = true angles) the controller sees only the model, so with link errors it commands
  // exactly what it commands on the perfect arm, in every row; what the arm is (the tip) differs.
  for (const std::string& method : {kKc, std::string("  - name: sqp\n    type: sqp\n    alpha: 0.9\n")}) {
    const io::Scenario ideal = scenario("  type: ideal\n", method, "2");
    const sim::Log perfect = sim::run(ideal, ideal.methods.front(), sim::default_controller_factory());
    const io::Scenario sc = scenario("  type: ideal\n  link_error_mm: 2\n", method, "2");
    const sim::Log real = sim::run(sc, sc.methods.front(), sim::default_controller_factory());
    EXPECT_TRUE(real.u_radps.col(0) == perfect.u_radps.col(0)) << method;
    EXPECT_TRUE(real.u_radps == perfect.u_radps) << method;
    EXPECT_TRUE(real.pm_m == perfect.pm_m) << method;
    EXPECT_GT((real.pe_m.col(0) - perfect.pe_m.col(0)).norm(), 1e-4) << method;
  }
}

TEST(ArmErrors, TheErrorGrowsWithTheSetting) {
  // The same seed's errors scale with the setting (delta = s z), and on the ideal plant the controller does not
  // see them: the largest tracking error grows with s, and at 2 mm exceeds the perfect arm's by more than 1 mm.
  double previous = -1.0, at_zero = 0.0;
  for (const double s_mm : {0.0, 0.5, 1.0, 2.0}) {
    const io::Scenario sc = scenario("  type: ideal\n  seed: 3\n  link_error_mm: " + std::to_string(s_mm) + "\n", kKc);
    const sim::Log log = sim::run(sc, sc.methods.front(), sim::default_controller_factory());
    const double max_error = log.e_m.colwise().norm().maxCoeff();
    if (s_mm == 0.0) at_zero = max_error;
    EXPECT_GT(max_error, previous) << s_mm << " mm";
    previous = max_error;
  }
  EXPECT_GT(previous - at_zero, 1e-3);
}

TEST(ArmErrors, StepsAllocateNothing) {
#ifndef HOLOTRACK_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc without AddressSanitizer (allocation_counter.hpp)";
#else
  const io::Scenario sc = scenario(kImperfect + "  link_error_mm: 1\n", kKc);
  const task::TrackingProblem problem = sc.problem_for(sc.methods.front());
  const auto controller = control::make_controller(problem, sc.methods.front());
  const auto plant = sim::make_plant(sc.plant, *problem.robot, problem.period_s);
  ASSERT_TRUE(plant->arm());
  sim::ClosedLoop loop(problem, *controller, *plant);
  sim::Log log = loop.start(sc.start_q, 2.0);
  const long before = test::allocation_count();
  for (int k = 0; k < log.rows(); ++k) loop.step(log, k);
  EXPECT_EQ(test::allocation_count() - before, 0);
#endif
}

}  // namespace
}  // namespace holotrack
