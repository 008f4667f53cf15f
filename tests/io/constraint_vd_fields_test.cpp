// A constraint's `vd` is read through ConstraintVelocity's field table: the unit spellings of the phase, the
// frequency, the per-row vectors, and the table's keys in the unknown-key check.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scenario_files.hpp"

namespace holotrack {
namespace {

const std::string kRows = "      rows: [[1, 0, 0, 0, 0, 0]]\n";

TEST(ConstraintVdFields, ReadsEveryKeyInSi) {
  const auto s = test::load_text(
      test::replace(test::base_scenario(), kRows,
                    kRows + "      vd: {offset: [0.01], amplitude: [0.02], omega_radps: 2, phase_deg: 90}\n"));
  const auto& vd = s.problem.constraints.front().vd;
  EXPECT_EQ(vd.omega_radps, 2.0);
  EXPECT_NEAR(vd.phase_rad, std::numbers::pi / 2, 1e-15);  // 90 deg, to the rounding of pi / 180
  // v_d(t) = offset + amplitude sin(omega t + phase): at t = 0.5 s, 0.01 + 0.02 cos(1) in closed form.
  Eigen::VectorXd at(1);
  vd.evaluate(0.5, at);
  EXPECT_NEAR(at[0], 0.01 + 0.02 * std::cos(1.0), 1e-15);
}

TEST(ConstraintVdFields, UnknownKeysAndBadValuesAreRefusedAtTheirLine) {
  const std::string b = test::base_scenario();
  test::expect_load_error(test::replace(b, kRows, kRows + "      vd: {phase_grad: 1}\n"),
                          "task.constraints.elbow_plane.vd.phase_grad", "phase_grad", "did you mean 'phase_rad'");
  test::expect_load_error(test::replace(b, kRows, kRows + "      vd: {omega_radps: fast}\n"),
                          "task.constraints.elbow_plane.vd.omega_radps", "omega_radps", "expected a number");
}

}  // namespace
}  // namespace holotrack
