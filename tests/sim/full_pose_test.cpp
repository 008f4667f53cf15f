// examples/full_pose.yaml end to end: every method tracks position and orientation, with the orientation error
// bounded by the discrete-loop estimate below; a position-only run of the same path, as a counter-check, lets the
// orientation wander far beyond that bound.
#include <gtest/gtest.h>

#include <cmath>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/control/orientation_reference.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

const std::string kExample = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/full_pose.yaml";

const control::MethodSpec& method(const io::Scenario& s, const std::string& label) {
  for (const auto& m : s.methods)
    if (m.label == label) return m;
  ADD_FAILURE() << "no method " << label;
  return s.methods.front();
}

// max_t |phi_d''(t)| (norm over the three angles) by central differences of the desired orientation.
double max_rpy_acceleration(const io::Scenario& s) {
  const double h = 1e-3;
  double out = 0.0;
  Eigen::Vector3d a, b, c, rate;
  for (double t = h; t < s.duration_s; t += 0.01) {
    s.problem.orientation_rpy->evaluate(t - h, a, rate);
    s.problem.orientation_rpy->evaluate(t, b, rate);
    s.problem.orientation_rpy->evaluate(t + h, c, rate);
    out = std::max(out, ((a - 2 * b + c) / (h * h)).norm());
  }
  return out;
}

TEST(FullPoseExample, EveryMethodTracksPositionAndOrientation) {
  const io::Scenario s = io::load_scenario(kExample);
  ASSERT_FALSE(s.problem.position_only);
  ASSERT_TRUE(s.problem.orientation_rpy);
  const double accel = max_rpy_acceleration(s);  // 0.060 rad/s^2 for this path
  for (const auto& m : s.methods) {
    const sim::Log log = sim::run(s, m, sim::default_controller_factory());
    ASSERT_TRUE(log.has_orientation());
    const analysis::Metrics metrics = analysis::compute_metrics(log);
    ASSERT_TRUE(metrics.orientation.present);
    EXPECT_EQ(metrics.count(control::StepStatus::Solved), log.rows()) << m.label;
    const double angle = metrics.orientation.max_angle_error_rad;
    RecordProperty(m.label + "_max_angle_error_rad", std::to_string(angle));
    std::printf("[ measured ] %s: max angle error %.3g rad, max |e_p| %.3g m\n", m.label.c_str(), angle,
                metrics.max_abs_error_m);
    if (m.kind == control::MethodKind::Sqp) {
      // SQP meets the pose equalities at the end of each period, where the next sample is taken: the error is
      // the solver's tolerance (1e-10) plus rounding.
      EXPECT_LT(angle, 1e-9) << m.label;
      EXPECT_LT(metrics.max_abs_error_m, 1e-9) << m.label;
    } else {
      // KC and QP: J_Ae u = phi_d' + K e_o holds at the start of each period and u is held for T, so per step the
      // error gains about T^2/2 |phi_d''| and loses K T e: it settles at T |phi_d''| / (2 K) (first order). The
      // factor 2 covers what that estimate leaves out (the arm's own path curves under a constant u, which also
      // moves pitch, whose desired value is constant). Measured: 1.07 (KC) and 1.08 (QP) times the estimate.
      const double gain = m.kind == control::MethodKind::Kc ? m.kc.kp_per_s.tail<3>().minCoeff() : m.qp.k1_per_s;
      const double estimate = s.problem.period_s * accel / (2 * gain);
      EXPECT_LT(angle, 2 * estimate) << m.label << " estimate " << estimate;
      EXPECT_GT(angle, 0.5 * estimate) << m.label << " (the estimate should be the right size, not just a bound)";
      EXPECT_LT(metrics.max_abs_error_m, 2e-4) << m.label;  // 85 um (KC) and 54 um (QP) measured
    }
  }
}

TEST(FullPoseExample, PositionOnlyTrackingLetsTheOrientationWander) {
  const io::Scenario s = io::load_scenario(kExample);
  io::Scenario position_only = io::load_scenario(
      kExample,
      {{"task.position_only", "true"}, {"task.orientation", "~"}, {"methods.kc.kp_per_s", "[2.5, 3.0, 3.75]"}});
  ASSERT_TRUE(position_only.problem.position_only);
  const sim::Log log = sim::run(position_only, method(position_only, "qp"), sim::default_controller_factory());
  EXPECT_FALSE(log.has_orientation());
  kinematics::Workspace ws(*s.problem.robot);
  double worst = 0.0;
  Eigen::Vector3d rpy_d, rate;
  for (int k = 0; k < log.rows(); ++k) {
    kinematics::compute_forward(*s.problem.robot, log.theta_rad.col(k), ws);
    s.problem.orientation_rpy->evaluate(log.t_s[k], rpy_d, rate);
    worst = std::max(worst, control::rotation_angle_between(
                                rpy_d, kinematics::rpy_from_rotation(kinematics::point_rotation(ws, s.problem.tip))));
  }
  std::printf("[ measured ] position-only QP: max angle from the desired orientation %.3g rad\n", worst);
  EXPECT_GT(worst, 0.05);  // 100 times the full-pose bound above
}

}  // namespace
}  // namespace holotrack
