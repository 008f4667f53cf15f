// examples/arms/*.yaml end to end: `holotrack run` on each arm's scenario as shipped (20 s; a run takes well under
// a second, so the duration is not shortened) with every method, and the outcomes read back from summary.json and
// log.csv: every step solved, the tip tracked, the constraint held, the joints inside the makers' limits.
//
// Bounds.
// - Tracking: max |e| <= 1 mm per axis. The methods feed the path's velocity forward. On the Panda's kinematic
//   plant what is left is its 10 Hz loop's lag, 1 / (2 pi 10) = 16 ms, times the path's peak axis speed, 19 mm/s
//   (30 mm at 2 pi / 10 rad/s): 0.3 mm. On the ideal plant KC and QP command the path's velocity at the start of a
//   period, so its acceleration a leaves a T^2 / 2 a period, which K_p removes at K_p T a period: a T / (2 K_p) =
//   47 mm/s^2 x 0.05 s / 7.5 /s = 0.31 mm for the iiwa's z term (30 mm at 4 pi / 10 rad/s). 1 mm is three times
//   those, and a fifth of the 5 mm the sweeps accept as an arm's accuracy (docs/outputs.md).
// - Constraint: the elbow point's drift along its row (max_abs_drift) and the trocar's distance from the shaft
//   (max_rcm_error_m) <= 0.5 mm: the elbow or the trocar held to half the tip's bound. Both are imposed at the
//   velocity level, exact to first order in a period, so what drifts is the second-order remainder, which grows
//   with the constraint point's speed, and the drift feedback (default k_c = 0.2 / T) keeps it from adding up.
//   KC and QP move the null space slowly (max|u| <= 0.07 of the limits) and stay below 0.02 mm; the SQP's objective
//   moves it at up to 0.6 of the limits, and its drift reaches 0.12 mm (iiwa): the bound keeps a factor of 4.
// - Commands: |u_i| <= the velocity limit the maker publishes (support/published_arms.cpp), read from log.csv;
//   joint angles strictly inside the published position limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_process.hpp"
#include "support/csv_table.hpp"
#include "support/published_arms.hpp"

namespace holotrack {
namespace {

namespace fs = std::filesystem;

constexpr double kTrackingBoundM = 1e-3;
constexpr double kConstraintBoundM = 5e-4;

struct ArmScenario {
  std::string file;  // under examples/arms/
  test::PublishedArm (*arm)();
  std::string constraint_key;  // the summary's measure of the constraint
};

// Test listings name the scenario file, not the struct's bytes.
void PrintTo(const ArmScenario& s, std::ostream* os) { *os << s.file; }

class ArmScenarios : public ::testing::TestWithParam<ArmScenario> {
 protected:
  const test::TempDirectory temp_{"holotrack_arm_scenarios_test"};
};

TEST_P(ArmScenarios, EveryMethodSolvesTracksAndKeepsTheConstraintAndTheLimits) {
  const ArmScenario& s = GetParam();
  const test::PublishedArm arm = s.arm();
  const std::string path = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/arms/" + s.file;
  const test::ProcessResult r = test::run_cli(temp_.root(), "run " + path + " --out results --no-report");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const fs::path results = temp_.root() / "results";
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(results / "summary.json"));
  ASSERT_EQ(summary["robot"]["dof"], arm.rows.size());
  std::vector<std::string> labels;  // the method kinds of the blocks
  for (const auto& m : summary["methods"]) {
    const std::string label = m["label"];
    labels.push_back(m["kind"]);
    const test::Csv log = test::read_csv(results / m["log"].get<std::string>());
    ASSERT_EQ(log.rows.size(), m["rows"].get<std::size_t>()) << label;
    ASSERT_GT(log.rows.size(), 100u) << label;
    for (const std::string& status : log.text("status")) ASSERT_EQ(status, "solved") << label;
    EXPECT_EQ(m["status_counts"]["solved"], log.rows.size()) << label;

    // The tracking error from the logged desired and actual tip (pd - pe), and the summary's figure of it.
    double e_max = 0.0;
    for (const char* axis : {"x", "y", "z"}) {
      const std::vector<double> pd = log.column(std::string("pd_") + axis), pe = log.column(std::string("pe_") + axis);
      for (std::size_t k = 0; k < pd.size(); ++k) e_max = std::max(e_max, std::abs(pd[k] - pe[k]));
    }
    EXPECT_LE(e_max, kTrackingBoundM) << label;
    EXPECT_NEAR(m["max_abs_error_m"].get<double>(), e_max, 1e-12) << label;
    EXPECT_LE(m[s.constraint_key].get<double>(), kConstraintBoundM) << label << " " << s.constraint_key;

    for (std::size_t i = 0; i < arm.rows.size(); ++i) {
      const std::string j = std::to_string(i + 1);
      double u_max = 0.0, theta_lo = INFINITY, theta_hi = -INFINITY;
      for (const double u : log.column("u_" + j)) u_max = std::max(u_max, std::abs(u));
      for (const double th : log.column("theta_" + j)) {
        theta_lo = std::min(theta_lo, th);
        theta_hi = std::max(theta_hi, th);
      }
      EXPECT_LE(u_max, arm.velocity_radps[i]) << label << " joint " << j;
      EXPECT_GT(theta_lo, arm.lower_rad[i]) << label << " joint " << j;
      EXPECT_LT(theta_hi, arm.upper_rad[i]) << label << " joint " << j;
    }
    std::cout << "[ outcome  ] " << s.file << " " << label << ": max|e| " << m["max_abs_error_m"].get<double>() * 1e3
              << " mm, " << s.constraint_key << " " << m[s.constraint_key].get<double>() * 1e3 << " mm, max|u|/lim "
              << m["max_velocity_ratio"].get<double>() << ", solved " << m["status_counts"]["solved"] << "/"
              << log.rows.size() << "\n";
  }
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  EXPECT_EQ(labels, (std::vector<std::string>{"kc", "qp", "sqp"}));  // every method kind ran
}

INSTANTIATE_TEST_SUITE_P(Shipped, ArmScenarios,
                         ::testing::Values(ArmScenario{"panda_elbow.yaml", &test::panda, "max_abs_drift"},
                                           ArmScenario{"iiwa14_elbow.yaml", &test::iiwa14, "max_abs_drift"},
                                           ArmScenario{"ur5e_rcm.yaml", &test::ur5e, "max_rcm_error_m"}),
                         [](const auto& param_info) { return param_info.param.arm().label; });

}  // namespace
}  // namespace holotrack
