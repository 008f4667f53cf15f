// The thesis scenarios' `sqp_recommended` block, run as shipped on the scenario's own plant (the kinematic plant:
// 10 Hz velocity loop, 10 ms latency, 14-bit encoders, the +-5 mm accuracy offset), judged by the commands it sends
// and against the scenario's KC blocks run in the same test:
//   4.5 (40 s, every alpha of {0, 0.5, 0.9, 1}): max abs(e + d) <= 1 mm, max abs(u) <= 0.3 rad/s, RMS |u(k) - u(k-1)|
//       within 3x of the smoother KC block's, every step solved, 10 mrad off every joint limit; at the block's alpha
//       W_r >= the best KC block's;
//   4.6 (12 s): every step solved and max abs(vc - vd) <= 1 mm/s on the plant after the first second.
// The thesis' own blocks in the same files miss these (max abs(u) at the velocity limit, 2 of 801 steps infeasible on
// 4.5, 6 of 241 on 4.6): the goals are about what the settings add, not what the program alone gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

io::Scenario thesis_scenario(const std::string& name) {
  return io::load_scenario(std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/" + name + ".yaml");
}

const control::MethodSpec& block(const io::Scenario& s, const std::string& label) {
  const auto it = std::find_if(s.methods.begin(), s.methods.end(), [&](const auto& m) { return m.label == label; });
  if (it == s.methods.end()) throw std::runtime_error(s.source + " has no method block " + label);
  return *it;
}

int unsolved(const analysis::Metrics& m) { return m.rows - m.count(control::StepStatus::Solved); }

TEST(RecommendedSqp, MeetsTheCommandGoalsOnTheThesis45StudyAtEveryAlpha) {
  const io::Scenario s = thesis_scenario("scleronomic_experiment");
  double kc_best_w_r = 0.0, kc_smoothest = 1e9;
  for (const auto& m : s.methods) {
    if (m.kind != control::MethodKind::Kc) continue;
    const auto kc = analysis::compute_metrics(sim::run(s, m, sim::default_controller_factory()));
    kc_best_w_r = std::max(kc_best_w_r, kc.W_r);
    kc_smoothest = std::min(kc_smoothest, kc.rms_command_change_radps);
  }
  ASSERT_GT(kc_best_w_r, 6.0);  // the shipped KC blocks: 6.714 and 6.484
  const control::MethodSpec recommended = block(s, "sqp_recommended");
  for (const double alpha : {0.0, 0.5, 0.9, 1.0}) {
    SCOPED_TRACE(alpha);
    control::MethodSpec method = recommended;
    method.sqp.alpha = alpha;
    const auto m = analysis::compute_metrics(sim::run(s, method, sim::default_controller_factory()));
    EXPECT_EQ(unsolved(m), 0);
    EXPECT_LE(m.max_abs_error_without_offset_m, 1e-3);
    EXPECT_LE(m.max_abs_command_radps, 0.3);
    EXPECT_LE(m.rms_command_change_radps, 3.0 * kc_smoothest);
    // and off the joint limits (KC k_b = 5 rides joint 3's upper limit: margin 0, 74 guard clips): 0.035 rad measured.
    EXPECT_GE(m.min_joint_margin_rad, 0.01);
    EXPECT_EQ(m.guard_clipped_steps, 0);
    if (alpha == recommended.sqp.alpha) {
      EXPECT_GE(m.W_r, kc_best_w_r);
    }
  }
}

TEST(RecommendedSqp, KeepsTheRheonomicConstraintOnThePlantAfterTheFirstSecond) {
  const io::Scenario s = thesis_scenario("rheonomic");
  const sim::Log log = sim::run(s, block(s, "sqp_recommended"), sim::default_controller_factory());
  const auto m = analysis::compute_metrics(log);
  EXPECT_EQ(unsolved(m), 0);
  double worst_mps = 0.0;
  for (int k = 0; k < log.t_s.size(); ++k)
    if (log.t_s[k] > 1.0) worst_mps = std::max(worst_mps, (log.vc_plant.col(k) - log.vd.col(k)).cwiseAbs().maxCoeff());
  EXPECT_LE(worst_mps, 1e-3);
}

}  // namespace
}  // namespace holotrack
