// read_waypoints_csv and the waypoint trajectory type: values, units, and errors naming the CSV file and line.
#include <gtest/gtest.h>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

TEST(WaypointsCsv, ReadsMetresAndMillimetres) {
  test::TempFolder dir;
  const auto m =
      io::read_waypoints_csv(dir.write("m.csv", "t_s,x_m,y_m,z_m\n0,0,0,0\n# a comment\n\n1.5, 0.01, -0.02, 0.03\n"));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[1].t_s, 1.5);
  EXPECT_EQ(m[1].position_m, Eigen::Vector3d(0.01, -0.02, 0.03));
  const auto mm = io::read_waypoints_csv(dir.write("mm.csv", "t_s,x_mm,y_mm,z_mm\r\n0,0,0,0\r\n2,10,-20,30\r\n"));
  ASSERT_EQ(mm.size(), 2u);
  EXPECT_LT((mm[1].position_m - Eigen::Vector3d(0.01, -0.02, 0.03)).norm(), 1e-17);  // 10 * 1e-3 and 0.01: one ulp
}

void expect_csv_error(const std::string& text, int line, const std::string& key, const std::string& part) {
  SCOPED_TRACE(text);
  test::TempFolder dir;
  const std::string path = dir.write("w.csv", text);
  try {
    io::read_waypoints_csv(path);
    ADD_FAILURE() << "read without error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().key, key) << e.what();
    EXPECT_NE(e.message().find(part), std::string::npos) << e.what();
  }
}

TEST(WaypointsCsv, ErrorsNameFileAndLine) {
  expect_csv_error("time,x,y,z\n0,0,0,0\n", 1, "header", "expected the header t_s,x_m,y_m,z_m");
  expect_csv_error("t_s,x_m,y_m,z_m\n0,0,0,0\n1,0,0\n", 3, "", "expected 4 comma-separated values");
  expect_csv_error("t_s,x_m,y_m,z_m\n0,0,0,0\n1,0,zero,0\n", 3, "y_m", "got 'zero'");
  expect_csv_error("t_s,x_m,y_m,z_m\n0,0,0,0\n# pause\n0,0,0,0.1\n", 4, "t_s", "increase strictly");
  expect_csv_error("t_s,x_m,y_m,z_m\n0,0,nan,0\n", 2, "y_m", "finite");
  expect_csv_error("t_s,x_m,y_m,z_m\n", 1, "", "at least one waypoint");
  expect_csv_error("", 0, "header", "empty file");
  EXPECT_THROW(io::read_waypoints_csv("/nonexistent/w.csv"), Error);
}

TEST(WaypointsCsv, ScenarioReadsTheFileRelativeToItself) {
  test::TempFolder dir;
  dir.write("path.csv", "t_s,x_mm,y_mm,z_mm\n0,0,0,0\n4,20,0,-10\n8,0,0,0\n");
  std::string text =
      test::replace(test::base_scenario(), "    type: thesis_4_9\n", "    type: waypoints\n    file: path.csv\n");
  const auto s = io::load_scenario(dir.write("s.yaml", text));
  EXPECT_TRUE(s.warnings.empty());
  const Eigen::Vector3d start = s.problem.trajectory->position_m(0.0);
  EXPECT_LT((s.problem.trajectory->position_m(4.0) - start - Eigen::Vector3d(0.02, 0, -0.01)).norm(), 1e-15);

  // A CSV error inside a scenario still names the CSV file and its line.
  dir.write("bad.csv", "t_s,x_m,y_m,z_m\n0,0,0,0\n0,1,1,1\n");
  text = test::replace(text, "file: path.csv", "file: bad.csv");
  try {
    io::load_scenario(dir.write("s2.yaml", text));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, dir.path("bad.csv"));
    EXPECT_EQ(e.where().line, 3);
  }
}

TEST(WaypointsCsv, AbsoluteWaypointsAwayFromTheStartWarn) {
  // relative: false puts the points in the base frame; the start tip (Table 4.2) is near (1.072, -0.106, 0.328) m,
  // so a first point at (1.072, -0.106, 0.318) is about 10 mm away: the warning must say so.
  test::TempFolder dir;
  const std::string text = test::replace(test::base_scenario(), "    type: thesis_4_9\n",
                                         "    type: waypoints\n    relative: false\n    points_m: [[0, 1.07225, "
                                         "-0.10623, 0.31828], [5, 1.08, -0.1, 0.33]]\n");
  const auto s = io::load_scenario(dir.write("s.yaml", text));
  kinematics::Workspace ws(*s.problem.robot);
  kinematics::compute_forward(*s.problem.robot, s.start_q, ws);
  const double gap_mm =
      1e3 * (kinematics::point_position_m(ws, s.problem.tip) - Eigen::Vector3d(1.07225, -0.10623, 0.31828)).norm();
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("task.trajectory"), std::string::npos) << s.warnings[0];
  char expected[32];
  std::snprintf(expected, sizeof expected, "is %.4g mm from", gap_mm);
  EXPECT_NE(s.warnings[0].find(expected), std::string::npos) << s.warnings[0] << " vs " << expected;
  EXPECT_NEAR(gap_mm, 10.0, 0.1);
}

}  // namespace
}  // namespace holotrack
