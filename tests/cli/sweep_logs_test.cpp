// `holotrack sweep --keep-logs` as a subprocess: one kept run per sweep point, each equal to `holotrack run` of that
// point (its log.csv column for column, its summary.json's metrics, the solve times aside) and to the sweep's own
// row of sweep.csv; runs/index.json in the order of sweep.csv; the same sweep.csv and pareto.csv as without the
// flag, which writes no runs/; and the refusal when the kept logs would not fit the disk.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_process.hpp"
#include "support/csv_table.hpp"
#include "support/thesis_scenario.hpp"

namespace {

namespace fs = std::filesystem;
namespace test = holotrack::test;
using nlohmann::json;

class SweepLogs : public ::testing::Test {
 protected:
  void SetUp() override { std::ofstream(dir_ / "short.yaml") << test::short_offset_kc_sqp_scenario("short"); }

  test::ProcessResult cli(const std::string& args) { return test::run_cli(dir_, args); }

  const test::TempDirectory temp_{"holotrack_sweep_logs_test"};
  const fs::path dir_ = temp_.root();
};

// Every column but the measured solve time, as text: %.17g, so equal text is the same double.
void expect_same_log(const fs::path& kept, const fs::path& ran) {
  const test::Csv a = test::read_csv(kept), b = test::read_csv(ran);
  ASSERT_EQ(a.header, b.header) << kept;
  ASSERT_EQ(a.rows.size(), b.rows.size()) << kept;
  ASSERT_GT(a.rows.size(), 20u) << kept;  // 1.5 s at 0.05 s (sqp) or 0.012 s (kc)
  const std::size_t solve = a.col("solve_us");
  ASSERT_LT(solve, a.header.size());
  for (std::size_t r = 0; r < a.rows.size(); ++r)
    for (std::size_t c = 0; c < a.header.size(); ++c)
      if (c != solve) ASSERT_EQ(a.rows[r][c], b.rows[r][c]) << kept << " row " << r << " column " << a.header[c];
}

TEST_F(SweepLogs, EveryPointsLogIsThatOfRunAtItsWeight) {
  const auto s = cli("sweep short.yaml --alpha 0:0.5:1 --kb 0,100 --keep-logs --jobs 2 --no-report --out kept");
  ASSERT_EQ(s.code, 0) << s.err;
  const test::Csv sweep = test::read_csv(dir_ / "kept" / "sweep.csv");
  ASSERT_EQ(sweep.rows.size(), 2u + 3u);  // the kc block's 2 gains, then the sqp block's 3 weights
  const json index = json::parse(test::read_file(dir_ / "kept" / "runs" / "index.json"));
  // One folder per row of sweep.csv, named by the block and its weights, in the rows' order.
  const std::vector<std::string> expected_folders{"runs/kc/k_b_0_k_r_0", "runs/kc/k_b_100_k_r_0", "runs/sqp/alpha_0",
                                                  "runs/sqp/alpha_0.5", "runs/sqp/alpha_1"};
  ASSERT_EQ(index["runs"].get<std::vector<std::string>>(), expected_folders);
  // Every file a kept run has: nothing half-written (no .tmp) is left.
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "kept" / "runs"))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();

  // `holotrack run` of each point: sqp through --alpha, kc's k_b through --set (the block is methods.0).
  const std::vector<std::string> runs{"--method kc --set methods.0.k_b=0", "--method kc --set methods.0.k_b=100",
                                      "--method sqp --alpha 0", "--method sqp --alpha 0.5", "--method sqp --alpha 1"};
  const std::vector<std::string> metrics{"W_b",
                                         "W_r",
                                         "max_abs_error_m",
                                         "max_abs_error_without_offset_m",
                                         "max_abs_vc_error",
                                         "min_joint_margin_rad",
                                         "max_velocity_ratio"};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(expected_folders[i]);
    const std::string out = "run" + std::to_string(i);
    const auto r = cli("run short.yaml " + runs[i] + " --no-report --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const fs::path kept = dir_ / "kept" / expected_folders[i];
    const std::string label = sweep.rows[i][sweep.col("label")];
    expect_same_log(kept / "log.csv", dir_ / out / label / "log.csv");
    const json mine = json::parse(test::read_file(kept / "summary.json"))["methods"][0];
    const json theirs = json::parse(test::read_file(dir_ / out / "summary.json"))["methods"][0];
    EXPECT_EQ(mine["log"], "log.csv");
    EXPECT_EQ(mine["settings"], theirs["settings"]);
    EXPECT_EQ(mine["rows"], theirs["rows"]);
    for (const auto& m : metrics) {
      EXPECT_EQ(mine[m].get<double>(), theirs[m].get<double>()) << m;
      // The sweep's own row: sweep.csv prints its in-memory metrics with %.17g, which reads back to the double.
      EXPECT_EQ(mine[m].get<double>(), std::stod(sweep.rows[i][sweep.col(m)])) << m;
    }
  }
}

TEST_F(SweepLogs, WithoutTheFlagNothingIsKeptAndTheResultsAreTheSame) {
  const auto a = cli("sweep short.yaml --alpha 0:0.5:1 --kb 0,100 --jobs 2 --no-report --out plain");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = cli("sweep short.yaml --alpha 0:0.5:1 --kb 0,100 --jobs 2 --no-report --keep-logs --out kept");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_FALSE(fs::exists(dir_ / "plain" / "runs"));
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir_ / "plain")) files.push_back(entry.path().filename());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"pareto.csv", "sweep.csv", "sweep_status.json"}));
  for (const char* name : {"sweep.csv", "pareto.csv", "sweep_status.json"})
    EXPECT_EQ(test::read_file(dir_ / "plain" / name), test::read_file(dir_ / "kept" / name)) << name;
  EXPECT_EQ(a.out.find("kept"), std::string::npos) << a.out;
  EXPECT_NE(b.out.find("kept 5 run logs"), std::string::npos) << b.out;

  // A new sweep in the same directory, without the flag: the old index goes, so no page links the old logs.
  ASSERT_EQ(cli("sweep short.yaml --alpha 0.25 --method sqp --no-report --out kept").code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "kept" / "runs" / "index.json"));
  // With it: the sqp block's old points go too, only the new one is there.
  ASSERT_EQ(cli("sweep short.yaml --alpha 0.25 --method sqp --no-report --keep-logs --out kept").code, 0);
  std::vector<std::string> points;
  for (const auto& entry : fs::directory_iterator(dir_ / "kept" / "runs" / "sqp"))
    points.push_back(entry.path().filename());
  EXPECT_EQ(points, std::vector<std::string>{"alpha_0.25"});
}

// The logs' bound (rows x the longest row, twice, and a summary each) against a disk said to have 100 kB free: refused
// with exit code 2, naming the option, before anything is written; the same sweep without the flag runs.
TEST_F(SweepLogs, RefusedWhenTheKeptLogsWouldNotFitTheDisk) {
  const auto r = test::run_shell(dir_, std::string("HOLOTRACK_TEST_FREE_BYTES=100000 ") + HOLOTRACK_CLI_PATH +
                                           " sweep short.yaml --alpha 0:0.5:1 --keep-logs --no-report --out full");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--keep-logs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("100000 bytes free"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "full" / "sweep.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "full" / "runs"));
  EXPECT_FALSE(fs::exists(dir_ / "full" / "sweep.journal"));
  const auto plain = test::run_shell(dir_, std::string("HOLOTRACK_TEST_FREE_BYTES=100000 ") + HOLOTRACK_CLI_PATH +
                                               " sweep short.yaml --alpha 0:0.5:1 --no-report --out full");
  EXPECT_EQ(plain.code, 0) << plain.err;
}

}  // namespace
