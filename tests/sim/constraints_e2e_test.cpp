// End-to-end outcomes of the constraint features on the example scenarios, in the closed loop:
//  * the constraint feedback (control/constraint_feedback.hpp) removes at least half of the constraint point's drift
//    on the noisy kinematic plant (examples/constraint_feedback.yaml: the thesis 4.5 study with 1 mrad of angle
//    noise), except where the drift is already below the measurement noise (the minimum-norm QP);
//  * the remote centre (examples/rcm_trocar.yaml) keeps the tool shaft within 1 mm of the trocar with every method;
//  * two holonomic constraints on different links: QP and SQP meet both, KC refuses them naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

std::string example_path(const std::string& name) {
  return std::string(HOLOTRACK_SOURCE_DIR) + "/examples/" + name + ".yaml";
}

const control::MethodSpec& method_named(const io::Scenario& s, const std::string& label) {
  for (const auto& m : s.methods)
    if (m.label == label) return m;
  throw std::runtime_error("no method " + label);
}

sim::Log run_log(const io::Scenario& s, const std::string& label) {
  return sim::run(s, method_named(s, label), sim::default_controller_factory());
}

analysis::Metrics run_metrics(const io::Scenario& s, const std::string& label) {
  return analysis::compute_metrics(run_log(s, label));
}

// max |drift| over the rows from t_s on (every constraint row).
double max_abs_drift_from(const sim::Log& log, double t_s) {
  const int from = static_cast<int>(std::ceil(t_s / log.period_s - 1e-9));
  return log.drift.rightCols(log.rows() - from).cwiseAbs().maxCoeff();
}

TEST(ConstraintFeedback, HalvesTheDriftOnTheNoisyPlant) {
  // examples/constraint_feedback.yaml: 20 s of the thesis 4.5 study on its kinematic plant (lag, latency, 14-bit
  // encoders) with 1 mrad of white noise on the measured angles. On: the file as it is (the default k_c = 0.2 / T);
  // off: k_c = 0 (the thesis).
  const auto s_on = io::load_scenario(example_path("constraint_feedback"));
  const auto s_off = io::load_scenario(example_path("constraint_feedback"), {{"task.constraint_feedback_per_s", "0"}});
  ASSERT_FALSE(s_on.problem.constraint_feedback_per_s.has_value());
  for (const std::string label : {"kc", "sqp", "sqp_horizon"}) {
    SCOPED_TRACE(label);
    const sim::Log log_off = run_log(s_off, label), log_on = run_log(s_on, label);
    const auto m_off = analysis::compute_metrics(log_off), m_on = analysis::compute_metrics(log_on);
    const double late_off = max_abs_drift_from(log_off, 1.0), late_on = max_abs_drift_from(log_on, 1.0);
    std::printf(
        "[ measured ] %s: rms drift %.3g -> %.3g m, final %.3g -> %.3g m, max %.3g -> %.3g m, "
        "max after 1 s %.3g -> %.3g m\n",
        label.c_str(), m_off.rms_drift, m_on.rms_drift, m_off.final_abs_drift, m_on.final_abs_drift,
        m_off.max_abs_drift, m_on.max_abs_drift, late_off, late_on);
    ASSERT_GT(m_off.rms_drift, 1e-4) << "the plant must make the constraint drift for the test to mean anything";
    EXPECT_LE(m_on.rms_drift, 0.5 * m_off.rms_drift);
    EXPECT_LE(m_on.final_abs_drift, 0.5 * m_off.final_abs_drift);
    EXPECT_EQ(m_on.count(control::StepStatus::Fallback), 0);
    if (label == "kc") {
      EXPECT_LE(m_on.max_abs_drift, 0.5 * m_off.max_abs_drift);
    } else {
      // The SQPs' largest drift is the start-up transient (t = 0.25 s, one time constant 1/k_c of the feedback, the
      // same with and without it), so their maximum is judged after the first second: measured 0.315 -> 0.081 mm
      // (sqp) and 0.279 -> 0.093 mm (sqp_horizon). Bounds: at most half of it without the feedback (measured a
      // quarter and a third), and 0.15 mm (1.6 times the larger measured value; the plant's noise is seeded).
      EXPECT_LE(late_on, 0.5 * late_off);
      EXPECT_LT(late_on, 0.15e-3);
    }
  }
  // The minimum-norm QP at its T = 0.012 s barely drifts without the feedback (measured 3 um RMS: no null-space
  // motion for the lag to spoil), below what the noisy measurements can see: 1 mrad on the elbow's ~0.4 m lever is
  // ~0.4 mm of estimate noise per sample, and k_c feeds it back. With the feedback its drift stays at that floor,
  // sigma sqrt(k_c T / (2 - k_c T)) = 0.13 mm for k_c T = 0.2 (measured 0.12 mm RMS; docs/methods.md).
  const auto q_off = run_metrics(s_off, "qp"), q_on = run_metrics(s_on, "qp");
  std::printf("[ measured ] qp: rms drift %.3g -> %.3g m\n", q_off.rms_drift, q_on.rms_drift);
  EXPECT_LT(q_off.rms_drift, 2e-5);
  EXPECT_LT(q_on.rms_drift, 2e-4);
  EXPECT_GT(q_on.rms_drift, 5.0 * q_off.rms_drift);  // the QP does apply the feedback (here: feeds the noise back)
}

TEST(RemoteCentre, ShaftStaysWithinOneMillimetreOfTheTrocar) {
  const auto s = io::load_scenario(example_path("rcm_trocar"));
  ASSERT_TRUE(s.problem.remote_centre.has_value());
  for (const auto& method : s.methods) {
    SCOPED_TRACE(method.label);
    const sim::Log log = sim::run(s, method, sim::default_controller_factory());
    const auto m = analysis::compute_metrics(log);
    ASSERT_EQ(log.rcm_error_m.size(), log.rows());
    EXPECT_LT(m.max_rcm_error_m, 1e-3);
    EXPECT_EQ(m.count(control::StepStatus::Fallback), 0);
    EXPECT_LT(m.max_abs_error_m, 5e-3);  // the tool tip still tracks its path (Baxter's accuracy)
  }
}

TEST(SeveralConstraints, QpAndSqpMeetTwoConstraintsOnDifferentLinksKcRefusesThem) {
  // examples/two_constraints.yaml: the thesis 4.5 elbow constraint (frame 4) plus a wrist constraint (the origin of F6
  // keeps zero velocity along z of its frame), 20 s on the ideal arm, every block of the file.
  const auto s = io::load_scenario(example_path("two_constraints"));
  ASSERT_EQ(s.problem.constraint_rows(), 2);
  ASSERT_EQ(s.methods.size(), 3u);
  for (const auto& method : s.methods) {
    SCOPED_TRACE(method.label);
    const sim::Log log = sim::run(s, method, sim::default_controller_factory());
    const auto m = analysis::compute_metrics(log);
    EXPECT_EQ(m.count(control::StepStatus::Solved), log.rows());
    // Each row at the level the method imposes it: QP at u (eq 3.28b), SQP at theta + uT (eq 3.84b); k_c = 0 in
    // the file, so v_d is the target. Rounding of the solvers (1e-10 tolerance), 1e-8 with |A| ~ 1 m.
    const Eigen::MatrixXd& vc = method.kind == control::MethodKind::Sqp ? log.vc_end : log.vc;
    for (int r = 0; r < 2; ++r) EXPECT_LT((vc.row(r) - log.vd.row(r)).cwiseAbs().maxCoeff(), 1e-8) << "row " << r;
    EXPECT_LT(m.max_abs_error_m, 5e-3);
  }
  const std::vector<std::pair<std::string, std::string>> with_kc{{"methods", "[{name: kc, type: kc}]"}};
  try {
    io::load_scenario(example_path("two_constraints"), with_kc);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("methods.kc.type"), std::string::npos) << text;
    EXPECT_NE(text.find("task.constraints.wrist"), std::string::npos) << text;
    EXPECT_NE(text.find("use qp or sqp"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace holotrack
