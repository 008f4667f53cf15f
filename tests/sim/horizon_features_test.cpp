// The receding-horizon SQP with the constraint features of the one-step SQP, end to end on the example scenarios
// (the sqp method of each, run with a horizon of N periods instead):
//  * examples/rcm_trocar.yaml: the tool shaft stays within 1 mm of the trocar (as every one-step method does);
//  * examples/full_pose.yaml: position and orientation met at the end of every period, as the one-step SQP does;
//  * the thesis 4.5 study on the noisy kinematic plant: the constraint feedback removes at least half of the drift;
//  * the thesis 4.6 study (rheonomic): the same, and its maximum too, where the one-step SQP's maximum grows.
#include <gtest/gtest.h>

#include <cstdio>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

std::string example_path(const std::string& name) {
  return std::string(HOLOTRACK_SOURCE_DIR) + "/examples/" + name + ".yaml";
}

// The scenario's method `label` with a horizon of N periods.
control::MethodSpec with_horizon(const io::Scenario& s, const std::string& label, int N) {
  for (auto m : s.methods)
    if (m.label == label) {
      m.sqp.horizon = N;
      m.label += "_horizon" + std::to_string(N);
      return m;
    }
  throw std::runtime_error("no method " + label);
}

analysis::Metrics run_metrics(const io::Scenario& s, const control::MethodSpec& m) {
  return analysis::compute_metrics(sim::run(s, m, sim::default_controller_factory()));
}

TEST(HorizonSqpFeatures, RemoteCentreStaysWithinOneMillimetreOfTheTrocar) {
  const auto s = io::load_scenario(example_path("rcm_trocar"));
  ASSERT_TRUE(s.problem.remote_centre.has_value());
  for (const int N : {5, 10}) {
    const auto method = with_horizon(s, "sqp", N);
    SCOPED_TRACE(method.label);
    const sim::Log log = sim::run(s, method, sim::default_controller_factory());
    const auto m = analysis::compute_metrics(log);
    std::printf("[ measured ] %s: max rcm error %.3g m, max |e_p| %.3g m, %d of %d solved\n", method.label.c_str(),
                m.max_rcm_error_m, m.max_abs_error_m, m.count(control::StepStatus::Solved), log.rows());
    ASSERT_EQ(log.rcm_error_m.size(), log.rows());
    EXPECT_LT(m.max_rcm_error_m, 1e-3);
    EXPECT_EQ(m.count(control::StepStatus::Fallback), 0);
    EXPECT_LT(m.max_abs_error_m, 5e-3);  // the tool tip still tracks its path (Baxter's accuracy)
  }
}

TEST(HorizonSqpFeatures, FullPoseMeetsPositionAndOrientationEveryPeriod) {
  const io::Scenario s = io::load_scenario(example_path("full_pose"));
  ASSERT_FALSE(s.problem.position_only);
  const auto run = [&](const control::MethodSpec& method) {
    const sim::Log log = sim::run(s, method, sim::default_controller_factory());
    const auto m = analysis::compute_metrics(log);
    EXPECT_TRUE(m.orientation.present);
    std::printf("[ measured ] %s: max angle error %.3g rad, max |e_p| %.3g m, %d of %d solved, %d infeasible\n",
                method.label.c_str(), m.orientation.max_angle_error_rad, m.max_abs_error_m,
                m.count(control::StepStatus::Solved), log.rows(), m.count(control::StepStatus::Infeasible));
    return m;
  };
  // The example's sqp (smoothing weight 0.1) with N = 5 and 10. As the one-step SQP (tests/sim/full_pose_test.cpp),
  // the pose equalities of stage 0 hold at the end of each period, where the ideal plant's next sample is taken. A few
  // steps stop at the iteration cap with |c| <= 5e-8 (the line search of the merit at rounding level, as on
  // examples/horizon_scleronomic.yaml, tests/sim/horizon_test.cpp): 1e-6 m and 1e-6 rad bound them, and at most 3
  // steps of 401 may end so (measured: 3 for N = 5 and N = 10, errors 5.1e-8 and 2.6e-8 rad).
  for (const int N : {5, 10}) {
    const auto method = with_horizon(s, "sqp", N);
    SCOPED_TRACE(method.label);
    const auto m = run(method);
    EXPECT_EQ(m.count(control::StepStatus::Infeasible), 0);
    EXPECT_EQ(m.count(control::StepStatus::Fallback), 0);
    EXPECT_LE(m.rows - m.count(control::StepStatus::Solved), 3);
    EXPECT_LT(m.orientation.max_angle_error_rad, 1e-6);
    EXPECT_LT(m.max_abs_error_m, 1e-6);
  }
  // Without the smoothing weight the one-step SQP's bang-bang optimum drives joint 3 into its upper limit faster than
  // the trust box lets it brake (infeasible steps, mm and tens of mrad of error; examples/full_pose.yaml); the
  // horizon's braking rows keep every step feasible and solved, with the pose met to the solver's tolerance (1e-10)
  // plus rounding.
  auto one_step = with_horizon(s, "sqp", 1);
  one_step.sqp.smoothing_weight = 0.0;
  one_step.label += "_unsmoothed";
  const auto m_one = run(one_step);
  EXPECT_GE(m_one.count(control::StepStatus::Infeasible), 1);
  EXPECT_GT(m_one.max_abs_error_m, 1e-3);
  auto horizon = with_horizon(s, "sqp", 10);
  horizon.sqp.smoothing_weight = 0.0;
  horizon.label += "_unsmoothed";
  const auto m_h = run(horizon);
  EXPECT_EQ(m_h.count(control::StepStatus::Solved), m_h.rows);
  EXPECT_LT(m_h.orientation.max_angle_error_rad, 1e-9);
  EXPECT_LT(m_h.max_abs_error_m, 1e-9);
}

TEST(HorizonSqpFeatures, ConstraintFeedbackHalvesTheDriftOnTheNoisyPlant) {
  // As tests/sim/constraints_e2e_test.cpp for the one-step methods: 20 s of the thesis 4.5 study on its kinematic
  // plant with 1 mrad of white noise on the measured angles; off: k_c = 0, on: 4 1/s.
  const std::vector<std::pair<std::string, std::string>> common{{"task.duration_s", "20"},
                                                                {"plant.angle_noise_rad", "0.001"}};
  auto off = common, on = common;
  off.emplace_back("task.constraint_feedback_per_s", "0");
  on.emplace_back("task.constraint_feedback_per_s", "4");
  const auto s_off = io::load_scenario(example_path("thesis/scleronomic_experiment"), off);
  const auto s_on = io::load_scenario(example_path("thesis/scleronomic_experiment"), on);
  for (const int N : {5, 10}) {
    const auto method = with_horizon(s_off, "sqp_a090", N);
    SCOPED_TRACE(method.label);
    const auto m_off = run_metrics(s_off, method), m_on = run_metrics(s_on, method);
    std::printf("[ measured ] %s: rms drift %.3g -> %.3g m, final |drift| %.3g -> %.3g m, max |drift| %.3g -> %.3g m\n",
                method.label.c_str(), m_off.rms_drift, m_on.rms_drift, m_off.final_abs_drift, m_on.final_abs_drift,
                m_off.max_abs_drift, m_on.max_abs_drift);
    ASSERT_GT(m_off.rms_drift, 1e-4) << "the plant must make the constraint drift for the test to mean anything";
    // Measured (on / off): rms 0.20 (N = 5) and 0.26 (N = 10), final 0.26 and 0.44; the one-step SQP 0.24 and 0.26.
    // The maximum is the start-up transient, as for the one-step SQP (constraints_e2e_test.cpp): not asserted.
    EXPECT_LE(m_on.rms_drift, 0.5 * m_off.rms_drift);
    EXPECT_LE(m_on.final_abs_drift, 0.5 * m_off.final_abs_drift);
    EXPECT_EQ(m_on.count(control::StepStatus::Solved), m_on.rows);
    EXPECT_EQ(m_on.count(control::StepStatus::Fallback), 0);
  }
}

TEST(HorizonSqpFeatures, ConstraintFeedbackRemovesTheRheonomicDriftAndItsMaximum) {
  // 12 s of the thesis 4.6 study on its kinematic plant (lag, latency, encoders, tip offset), sqp_a036 with N = 5,
  // smoothing 0.01 and tolerance 1e-6 (as examples/horizon_scleronomic.yaml); off: k_c = 0, on: 4 1/s. The one-step
  // SQP runs theta_3 into its limit at t = 7.2 s, where the feedback's demands raise its maximum drift
  // (docs/methods.md); the horizon brakes ahead of the limit and solves every step, so the feedback lowers the maximum
  // as well.
  const auto load = [](const std::string& k_c) {
    return io::load_scenario(example_path("thesis/rheonomic"), {{"task.constraint_feedback_per_s", k_c},
                                                                {"methods.sqp_a036.horizon", "5"},
                                                                {"methods.sqp_a036.smoothing_weight", "0.01"},
                                                                {"methods.sqp_a036.tolerance", "1e-6"}});
  };
  const auto s_off = load("0"), s_on = load("4");
  const auto method = [](const io::Scenario& s) {
    for (const auto& m : s.methods)
      if (m.label == "sqp_a036") return m;
    throw std::runtime_error("no method sqp_a036");
  };
  const auto m_off = run_metrics(s_off, method(s_off)), m_on = run_metrics(s_on, method(s_on));
  std::printf(
      "[ measured ] 4.6 horizon 5: rms drift %.3g -> %.3g m, final |drift| %.3g -> %.3g m, max |drift| %.3g -> %.3g m, "
      "max |e| %.3g -> %.3g m\n",
      m_off.rms_drift, m_on.rms_drift, m_off.final_abs_drift, m_on.final_abs_drift, m_off.max_abs_drift,
      m_on.max_abs_drift, m_off.max_abs_error_m, m_on.max_abs_error_m);
  ASSERT_GT(m_off.rms_drift, 5e-5) << "the plant must make the constraint drift for the test to mean anything";
  // Measured (off -> on): rms 0.126 -> 0.045 mm, final 0.070 -> 0.014 mm, max 0.41 -> 0.28 mm, max |e| 5.0 -> 4.9 mm.
  EXPECT_LE(m_on.rms_drift, 0.5 * m_off.rms_drift);
  EXPECT_LE(m_on.final_abs_drift, 0.5 * m_off.final_abs_drift);
  EXPECT_LT(m_on.max_abs_drift, m_off.max_abs_drift);
  EXPECT_EQ(m_on.count(control::StepStatus::Solved), m_on.rows);
  EXPECT_EQ(m_off.count(control::StepStatus::Solved), m_off.rows);
  EXPECT_LT(m_on.max_abs_error_m, 6e-3);  // Baxter's 5 mm tip offset of the plant, plus 1 mm
}

}  // namespace
}  // namespace holotrack
