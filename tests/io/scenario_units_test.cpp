// The _mm and _deg spellings convert to SI: a scenario written in mm and degrees equals one written in m and rad.
#include <gtest/gtest.h>

#include <numbers>

#include "holotrack/io/scenario.hpp"
#include "holotrack/task/waypoint_trajectory.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

std::string scenario(const std::string& units) {
  const bool mm = units == "mm";
  const std::string L = mm ? "_mm" : "_m", A = mm ? "_deg" : "_rad";
  auto len = [&](const std::string& si, const std::string& milli) { return mm ? milli : si; };
  auto ang = [&](const std::string& si, const std::string& deg) { return mm ? deg : si; };
  return "model:\n  urdf: " + test::thesis_urdf() + "\n  tip_link: thesis_end_effector\n" + "  tool_offset" + L + ": " +
         len("[0, 0.01, 0.02]", "[0, 10, 20]") + "\n" + "  limits:\n    position_lower" + A + ": " +
         ang("[-pi/2, -pi/2, -pi, -0.05, -pi, -pi/2, -pi]", "[-90, -90, -180, -2.8647889756541161, -180, -90, -180]") +
         "\n" + "    velocity_max_" + (mm ? "degps" : "radps") + ": " +
         ang("[pi/2, pi/2, pi/2, pi/2, pi, pi, pi]", "[90, 90, 90, 90, 180, 180, 180]") + "\n" + "start:\n  q" + A +
         ": " + ang("[pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]", "[30, -30, 60, 45, -60, 45, 0]") + "\n" +
         "task:\n  period_s: 0.05\n  duration_s: 10\n  trajectory:\n    type: waypoints\n" + "    points" + L + ": " +
         len("[[0, 0, 0, 0], [2, 0.015, -0.045, 0.03], [5, 0, 0.01, 0]]",
             "[[0, 0, 0, 0], [2, 15, -45, 30], [5, 0, 10, 0]]") +
         "\n" + "  constraints:\n    - name: c\n      link: right_lower_elbow\n      offset" + L + ": " +
         len("[0.05, 0, 0]", "[50, 0, 0]") + "\n" +
         "      rows: [[1, 0, 0, 0, 0, 0]]\n      vd: {offset: [0], amplitude: [0.01], omega_radps: 1, phase" + A +
         ": " + ang("pi/2", "90") + "}\n" + "plant:\n  encoder_resolution" + A + ": " + ang("pi/180", "1") +
         "\n  angle_noise" + A + ": " + ang("pi/360", "0.5") + "\n" + "  position_disturbance" + L + ": " +
         len("0.005", "5") + "\n";
}

TEST(ScenarioUnits, MillimetresAndDegreesEqualMetresAndRadians) {
  test::TempFolder dir;
  const auto si = io::load_scenario(dir.write("si.yaml", scenario("si")));
  const auto mm = io::load_scenario(dir.write("mm.yaml", scenario("mm")));
  // Each value is a product of one decimal and pi/180 or 1e-3: a couple of ulps apart at most.
  const double tol = 1e-15;
  EXPECT_LT((si.start_q - mm.start_q).norm(), tol);
  EXPECT_NEAR(si.start_q[0], pi / 6, tol);
  const auto& lsi = si.problem.robot->limits();
  const auto& lmm = mm.problem.robot->limits();
  EXPECT_LT((lsi.position_lower - lmm.position_lower).norm(), tol);
  EXPECT_LT((lsi.velocity_max - lmm.velocity_max).norm(), tol);
  EXPECT_NEAR(lmm.velocity_max[4], pi, tol);
  EXPECT_LT((si.problem.tip.offset_in_frame_m - mm.problem.tip.offset_in_frame_m).norm(), tol);
  EXPECT_LT(
      (si.problem.constraints[0].point.offset_in_frame_m - mm.problem.constraints[0].point.offset_in_frame_m).norm(),
      tol);
  EXPECT_NEAR(mm.problem.constraints[0].point.offset_in_frame_m.x(), 0.05, tol);
  EXPECT_NEAR(mm.problem.constraints[0].vd.phase_rad, pi / 2, tol);
  EXPECT_NEAR(mm.plant.encoder_resolution_rad, pi / 180, tol);
  EXPECT_NEAR(mm.plant.angle_noise_rad, pi / 360, tol);
  EXPECT_NEAR(mm.plant.position_disturbance_m, 0.005, tol);
  for (double t : {0.0, 1.0, 2.0, 3.5, 5.0, 7.0})
    EXPECT_LT((si.problem.trajectory->position_m(t) - mm.problem.trajectory->position_m(t)).norm(), 1e-14) << t;
  // The waypoints are relative to p(0): at t = 2 s the tip is 15, -45, 30 mm away from the start.
  const Eigen::Vector3d start = mm.problem.trajectory->position_m(0.0);
  EXPECT_LT((mm.problem.trajectory->position_m(2.0) - start - Eigen::Vector3d(0.015, -0.045, 0.03)).norm(), 1e-15);
}

TEST(ScenarioUnits, ToolOffsetMovesTheTipAlongTheTipLinkFrame) {
  // thesis_end_effector sits 0.12245 m along z of right_hand, which sits 0.11355 m along z of F7 (the URDF):
  // a tool offset of [0, 0, 10] mm on it is 0.13245 m along z of F7.
  test::TempFolder dir;
  const auto s = io::load_scenario(dir.write("s.yaml", scenario("mm")));
  EXPECT_EQ(s.problem.tip.frame, 7);
  EXPECT_NEAR(s.problem.tip.offset_in_frame_m.z(), 0.11355 + 0.12245 + 0.02, 1e-12);
  EXPECT_NEAR(s.problem.tip.offset_in_frame_m.y(), 0.01, 1e-12);
}

}  // namespace
}  // namespace holotrack
