// The node's log: rows as recorded, read back from the CSV; overflow counted; allocation-free record().
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "holotrack/error.hpp"
#include "holotrack_ros/control_log.hpp"
#include "support/allocation_counter.hpp"

namespace holotrack::ros_nodes {
namespace {

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(ControlLog, WritesWhatWasRecordedAndCountsOverflow) {
  ControlLog log(2, {"a", "b"});
  const Eigen::Vector2d theta(0.1, -0.2), u(1.0 / 3.0, 2.0);
  const Eigen::Vector3d e(1e-3, -2e-3, 3e-3);
  const Eigen::Vector2d stop(0.0, 0.0);
  const long before = test::allocation_count();
  log.record(0.0, 1e-4, 0.002, false, control::StepStatus::Solved, theta, u, e);
  log.record(0.05, 0.0501, 0.2, true, control::StepStatus::Solved, theta, stop, e);
  log.record(0.10, 0.1002, 0.01, false, control::StepStatus::Solved, theta, u, e);
#ifdef HOLOTRACK_COUNT_MALLOC
  EXPECT_EQ(test::allocation_count() - before, 0);
#else
  (void)before;
#endif
  EXPECT_EQ(log.rows(), 2);
  EXPECT_EQ(log.dropped(), 1);

  const std::string path = (std::filesystem::temp_directory_path() / "holotrack_ros_log_test.csv").string();
  log.write_csv(path);
  const auto rows = read_csv(path);
  ASSERT_EQ(rows.size(), 3u);
  ASSERT_EQ(rows[0].size(), 5u + 2 + 2 + 3);
  EXPECT_EQ(rows[0][5], "theta_a_rad");
  EXPECT_EQ(rows[0][8], "u_b_radps");
  EXPECT_EQ(rows[1][4], "solved");
  EXPECT_EQ(std::stod(rows[1][7]), 1.0 / 3.0);  // 17 digits: the double comes back exactly
  EXPECT_EQ(rows[2][3], "1");
  EXPECT_EQ(std::stod(rows[2][7]), 0.0);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove(path);

  EXPECT_THROW(log.write_csv("/nonexistent-dir/log.csv"), Error);
  EXPECT_FALSE(std::filesystem::exists("/nonexistent-dir/log.csv"));
}

}  // namespace
}  // namespace holotrack::ros_nodes
