// `holotrack run` in bounded memory (docs/outputs.md, docs/reliability.md): a run whose log.csv is larger than
// the address space it is allowed (ulimit -v, i.e. setrlimit RLIMIT_AS, in the shell that starts it) completes,
// and its outputs equal an in-memory run's: log.csv against write_log_csv of sim::run's Log in this process
// (byte for byte but for the wall-clock solve_us column), summary.json against the whole-array formulas over that
// Log with the file's own solve_us column read back (a second pass over log.csv). Runs that cannot fit are
// refused before they start: a row count beyond an int (duration_s: 1e9, which once ended in std::bad_alloc),
// and a log larger than the disk's free space (injected through HOLOTRACK_TEST_FREE_BYTES, read only for tests).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "holotrack/io/csv_log.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"
#include "sim/whole_array_metrics.hpp"
#include "support/cli_process.hpp"
#include "support/thesis_scenario.hpp"

namespace holotrack {
namespace {

namespace fs = std::filesystem;

// The 4.5 study with one KC block on the ideal plant (deterministic but for solve_us).
std::string study(const std::string& duration_s) {
  return test::thesis_4_5_scenario_head("long", duration_s, true) +
         "plant:\n"
         "  type: ideal\n"
         "methods:\n"
         "  - {name: kc, type: kc, kp_per_s: [2.5, 3.0, 3.75], k_b: 5, k_r: 10}\n";
}

// The CSV text's lines with the cells of column `name` emptied (solve_us: wall-clock, never reproducible).
std::vector<std::string> without_column(const std::string& csv, const std::string& name, std::vector<double>* cut) {
  std::vector<std::string> lines;
  std::istringstream in(csv);
  std::string line;
  std::size_t column = 0;
  while (std::getline(in, line)) {
    std::size_t start = 0;
    for (std::size_t c = 0; c < column; ++c) start = line.find(',', start) + 1;
    if (lines.empty()) {
      for (std::size_t at = 0; line.compare(at, name.size() + 1, name + ",") != 0; at = line.find(',', at) + 1)
        ++column;
      start = 0;
      for (std::size_t c = 0; c < column; ++c) start = line.find(',', start) + 1;
    } else {
      const std::size_t end = line.find(',', start);
      if (cut) cut->push_back(std::stod(line.substr(start, end - start)));
      line.erase(start, end - start);
    }
    lines.push_back(line);
  }
  return lines;
}

TEST(LongRun, ALogLargerThanTheMemoryCapStreamsAndEqualsAnInMemoryRun) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "an address-space cap cannot apply under AddressSanitizer (it reserves terabytes)";
#endif
  test::TempDirectory dir("holotrack_long");
  // 3000 s at T = 0.05 s: 60001 rows, about 58 MB of log.csv; the in-memory path (the Log and the CSV text at
  // once) needed more than twice that, and failed with std::bad_alloc under this cap.
  constexpr long kCapKiB = 48 * 1024;
  const std::string scenario = dir.write("long.yaml", study("3000"));
  const test::ProcessResult r =
      test::run_shell(dir.root(), "ulimit -v " + std::to_string(kCapKiB) + " && exec " + HOLOTRACK_CLI_PATH +
                                      " run long.yaml --no-report --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path log_csv = dir.root() / "out" / "kc" / "log.csv";
  ASSERT_TRUE(fs::exists(log_csv));
  EXPECT_GT(fs::file_size(log_csv), static_cast<std::uintmax_t>(kCapKiB) * 1024) << "the cap must be below the log";
  EXPECT_FALSE(fs::exists(dir.root() / "out" / "kc" / "log.csv.tmp"));
  EXPECT_FALSE(fs::exists(dir.root() / "out" / "kc" / "solve_us.tmp"));

  // The same run in memory, in this process (no cap).
  const io::Scenario s = io::load_scenario(scenario);
  sim::Log log = sim::run(s, s.methods.front(), sim::default_controller_factory());
  ASSERT_EQ(log.rows(), 60001);
  std::ostringstream text;
  io::write_log_csv(log, text);
  std::vector<double> file_solve_us;
  const std::vector<std::string> streamed = without_column(test::read_file(log_csv), "solve_us", &file_solve_us);
  const std::vector<std::string> in_memory = without_column(text.str(), "solve_us", nullptr);
  ASSERT_EQ(streamed.size(), in_memory.size());
  for (std::size_t k = 0; k < streamed.size(); ++k) ASSERT_EQ(streamed[k], in_memory[k]) << "line " << k + 1;

  // summary.json: the whole-array metrics of that log with the streamed run's solve times.
  ASSERT_EQ(file_solve_us.size(), static_cast<std::size_t>(log.rows()));
  for (int k = 0; k < log.rows(); ++k) log.solve_us[k] = file_solve_us[static_cast<std::size_t>(k)];
  const analysis::Metrics m = test::whole_array_metrics(log);
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(dir.root() / "out" / "summary.json"));
  const nlohmann::json& run = summary.at("methods").at(0);
  EXPECT_EQ(run.at("rows").get<int>(), m.rows);
  EXPECT_FALSE(run.at("partial").get<bool>());
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(run.at("ise").at(a).get<double>(), m.ise[a]);
    EXPECT_EQ(run.at("iae").at(a).get<double>(), m.iae[a]);
    EXPECT_EQ(run.at("itae").at(a).get<double>(), m.itae[a]);
    EXPECT_EQ(run.at("itse").at(a).get<double>(), m.itse[a]);
    EXPECT_EQ(run.at("l2").at(a).get<double>(), m.l2[a]);
  }
  EXPECT_EQ(run.at("max_error_norm_m").get<double>(), m.max_error_norm_m);
  EXPECT_EQ(run.at("W_b").get<double>(), m.W_b);
  EXPECT_EQ(run.at("W_r").get<double>(), m.W_r);
  EXPECT_EQ(run.at("max_abs_vc_error").get<double>(), m.vc.max_abs);
  EXPECT_EQ(run.at("rms_vc_error").get<double>(), m.vc.rms);
  EXPECT_EQ(run.at("rms_vc_end_error").get<double>(), m.vc_end.rms);
  EXPECT_EQ(run.at("rms_vc_plant_error").get<double>(), m.vc_plant.rms);
  EXPECT_EQ(run.at("max_abs_drift").get<double>(), m.max_abs_drift);
  EXPECT_EQ(run.at("rms_drift").get<double>(), m.rms_drift);
  EXPECT_EQ(run.at("min_joint_margin_rad").get<double>(), m.min_joint_margin_rad);
  EXPECT_EQ(run.at("max_velocity_ratio").get<double>(), m.max_velocity_ratio);
  EXPECT_EQ(run.at("rms_command_change_radps").get<double>(), m.rms_command_change_radps);
  EXPECT_EQ(run.at("solve_us").at("median").get<double>(), m.solve_us.median_us);
  EXPECT_EQ(run.at("solve_us").at("p99").get<double>(), m.solve_us.p99_us);
  EXPECT_EQ(run.at("solve_us").at("max").get<double>(), m.solve_us.max_us);
}

// Exit code 2 (a user error, not "internal error"), one line naming the scenario file and task.duration_s, and
// nothing written.
void expect_refused(const test::TempDirectory& dir, const test::ProcessResult& r, const std::string& says) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(dir.path("long.yaml") + ": task.duration_s: expected"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.root() / "out")) << "a refused run writes nothing";
}

TEST(LongRun, ADurationWhoseRowsOverflowIsRefusedBeforeItStarts) {
  test::TempDirectory dir("holotrack_long");
  dir.write("long.yaml", study("1e9"));
  const test::ProcessResult r = test::run_cli(dir.root(), "run " + dir.path("long.yaml") + " --no-report --out out");
  // 1e9 s / 0.05 s + 1 rows.
  expect_refused(dir, r, "got duration_s = 1e+09 s at T = 0.05 s: 20000000001 rows");
}

TEST(LongRun, ALogLargerThanTheFreeSpaceIsRefusedBeforeItStarts) {
  test::TempDirectory dir("holotrack_long");
  dir.write("long.yaml", study("40"));
  // 801 rows of 51 cells: at most 801 (48 x 25 + 2 x 12 + 15 + 1 + 8 solve-time bytes) and the header = 1000042
  // bytes, above 1e6 (the bound is checked in MaxLogCsvRowBytes.BoundsEveryRowWritten) ...
  const std::string run = std::string("HOLOTRACK_TEST_FREE_BYTES=1000000 ") + HOLOTRACK_CLI_PATH + " run " +
                          dir.path("long.yaml") + " --no-report --out out";
  const test::ProcessResult refused = test::run_shell(dir.root(), run);
  expect_refused(dir, refused, "the disk has 1000000 bytes free");
  EXPECT_NE(refused.err.find("duration_s = 40 s needs up to 1000042 bytes"), std::string::npos) << refused.err;
  // ... and below 2e6, which lets the same run through.
  const test::ProcessResult fits =
      test::run_shell(dir.root(), std::string("HOLOTRACK_TEST_FREE_BYTES=2000000 ") + HOLOTRACK_CLI_PATH + " run " +
                                      dir.path("long.yaml") + " --no-report --out out");
  EXPECT_EQ(fits.code, 0) << fits.err;
  EXPECT_LT(fs::file_size(dir.root() / "out" / "kc" / "log.csv"), 2000000u);
}

}  // namespace
}  // namespace holotrack
