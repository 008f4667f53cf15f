// The default scenario's `qp_recommended` block (examples/thesis/scleronomic_experiment.yaml, the thesis 4.5 study),
// run as shipped on the scenario's kinematic plant and judged by the commands it sends, against the scenario's KC
// blocks and against itself without its velocity cost (then it is the thesis' QP law with 4.4's weights):
//   with velocity_weight: every step solved, max abs(u) <= 0.3 rad/s, RMS |u(k) - u(k-1)| within 1.5x of the rougher
//   KC block's, no guard clip, 10 mrad off every joint limit, the tip within 1 mm of the path (offset removed), W_r
//   within 2 % of the best KC block's;
//   without it: the command reaches the wrist joints' 4 rad/s velocity limit, as the thesis' QP does.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack {
namespace {

TEST(RecommendedQp, SendsCommandsLikeKcOnTheThesis45Study) {
  const io::Scenario s =
      io::load_scenario(std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml");
  double kc_best_w_r = 0.0, kc_roughest = 0.0;
  for (const auto& m : s.methods) {
    if (m.kind != control::MethodKind::Kc) continue;
    const auto kc = analysis::compute_metrics(sim::run(s, m, sim::default_controller_factory()));
    kc_best_w_r = std::max(kc_best_w_r, kc.W_r);
    kc_roughest = std::max(kc_roughest, kc.rms_command_change_radps);
  }
  ASSERT_GT(kc_best_w_r, 6.0);  // the shipped KC blocks: 6.714 and 6.484
  const auto it =
      std::find_if(s.methods.begin(), s.methods.end(), [](const auto& m) { return m.label == "qp_recommended"; });
  ASSERT_NE(it, s.methods.end());
  ASSERT_GT(it->qp.velocity_weight, 0.0);
  const auto m = analysis::compute_metrics(sim::run(s, *it, sim::default_controller_factory()));
  EXPECT_EQ(m.count(control::StepStatus::Solved), m.rows);
  EXPECT_LE(m.max_abs_command_radps, 0.3);
  EXPECT_LE(m.rms_command_change_radps, 1.5 * kc_roughest);
  EXPECT_EQ(m.guard_clipped_steps, 0);
  EXPECT_GE(m.min_joint_margin_rad, 0.01);
  EXPECT_LE(m.max_abs_error_without_offset_m, 1e-3);
  EXPECT_GE(m.W_r, 0.98 * kc_best_w_r);

  control::MethodSpec thesis_law = *it;
  thesis_law.qp.velocity_weight = 0.0;
  const auto t = analysis::compute_metrics(sim::run(s, thesis_law, sim::default_controller_factory()));
  EXPECT_GE(t.max_abs_command_radps, 0.99 * 4.0);
  std::cout << "[ measured ] qp_recommended: max abs(u) " << m.max_abs_command_radps << " rad/s, RMS du "
            << m.rms_command_change_radps << " (KC up to " << kc_roughest << "), W_r " << m.W_r << " (KC best "
            << kc_best_w_r << "), max abs(e + d) " << m.max_abs_error_without_offset_m << " m; without w_v: max abs(u) "
            << t.max_abs_command_radps << "\n";
}

}  // namespace
}  // namespace holotrack
