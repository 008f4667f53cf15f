// The receding-horizon SQP end to end on examples/horizon_scleronomic.yaml (thesis 4.5 with a tight trust box): the
// one-step SQP of eq 3.83 has stretches of infeasible steps with errors of several mm, the horizon variant (N = 10)
// has none, and its commands change less from one period to the next.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

struct Outcome {
  int not_solved = 0, infeasible = 0;
  double max_error_m = 0.0;
  double rms_du_radps = 0.0;  // RMS over the run of |u(k) - u(k-1)|
};

std::map<std::string, Outcome> run_example(const std::string& plant, const std::string& duration_s) {
  const io::Scenario s = io::load_scenario(std::string(HOLOTRACK_SOURCE_DIR) + "/examples/horizon_scleronomic.yaml",
                                           {{"task.duration_s", duration_s}, {"plant.type", plant}});
  std::map<std::string, Outcome> out;
  for (const auto& method : s.methods) {
    const sim::Log log = sim::run(s, method, sim::default_controller_factory());
    const analysis::Metrics m = analysis::compute_metrics(log);
    Outcome o;
    o.not_solved = log.rows() - m.count(control::StepStatus::Solved);
    o.infeasible = m.count(control::StepStatus::Infeasible);
    o.max_error_m = m.max_abs_error_m;
    double sum = 0.0;
    for (int k = 1; k < log.rows(); ++k) sum += (log.u_radps.col(k) - log.u_radps.col(k - 1)).squaredNorm();
    o.rms_du_radps = std::sqrt(sum / (log.rows() - 1));
    // Every command inside the velocity limits (the guard's contract, whatever the solver did).
    for (int k = 0; k < log.rows(); ++k)
      for (int i = 0; i < log.dof(); ++i)
        EXPECT_LE(std::abs(log.u_radps(i, k)), s.problem.robot->limits().velocity_max[i] * (1 + 1e-12)) << method.label;
    out[method.label] = o;
  }
  return out;
}

TEST(HorizonSqp, RemovesTheInfeasibleStepsOfTheOneStepSqpOnTheIdealArm) {
  auto r = run_example("ideal", "10");
  // The one-step SQP with epsilon = 0.1 rad/s: joint 3 runs into its limit at ~1.9 rad/s (t = 1.5 s) and the
  // equalities fail for stretches (measured: 107 infeasible steps in 10 s, 57.9 mm; the issue says 5-25 mm).
  EXPECT_GE(r["sqp_eps01"].infeasible, 10);
  EXPECT_GT(r["sqp_eps01"].max_error_m, 0.005);
  EXPECT_GE(r["sqp_eps02"].infeasible, 1);  // measured: 2 steps, 2.6 mm
  for (const std::string label : {"horizon10_eps01", "horizon10_eps02"}) {
    SCOPED_TRACE(label);
    EXPECT_EQ(r[label].infeasible, 0);
    EXPECT_EQ(r[label].not_solved, 0);
    // p_d(t + T) = FK(theta + u T) each solved step and the ideal arm moves exactly so: the error is within the
    // example's equality tolerance (1e-6 m; measured ~1e-10 m).
    EXPECT_LT(r[label].max_error_m, 1e-6);
  }
  // Smoother commands: the one-step optimum is bang-bang on the trust box and jumps where the physical box wins
  // (measured over 20 s: RMS |du| 0.24 / 0.22 rad/s against 0.04 / 0.06 rad/s for the horizon).
  EXPECT_LT(r["horizon10_eps01"].rms_du_radps, 0.5 * r["sqp_eps01"].rms_du_radps);
  EXPECT_LT(r["horizon10_eps02"].rms_du_radps, 0.5 * r["sqp_eps02"].rms_du_radps);
}

TEST(HorizonSqp, StaysWithinBaxtersAccuracyOnTheKinematicArm) {
  auto r = run_example("kinematic", "10");
  // The realistic plant adds a 5 mm slow disturbance of the tip, lag and quantisation: the horizon variant stays at
  // the disturbance's level (6 mm allows 1 mm above it), the one-step SQP does not (measured over 10 s: 210 mm and
  // 133 infeasible steps at 0.1 rad/s; 15.8 mm and 12 infeasible at 0.2).
  for (const std::string label : {"horizon10_eps01", "horizon10_eps02"}) {
    SCOPED_TRACE(label);
    EXPECT_LE(r[label].infeasible, 2);
    EXPECT_LT(r[label].max_error_m, 0.006);
  }
  EXPECT_GT(r["sqp_eps01"].max_error_m, 0.01);
  EXPECT_GT(r["sqp_eps02"].max_error_m, 0.01);
  EXPECT_LT(r["horizon10_eps01"].rms_du_radps, 0.5 * r["sqp_eps01"].rms_du_radps);
  EXPECT_LT(r["horizon10_eps02"].rms_du_radps, 0.5 * r["sqp_eps02"].rms_du_radps);
}

}  // namespace
}  // namespace holotrack
