// SIGINT/SIGTERM during `holotrack run` and `holotrack sweep` (docs/reliability.md), end to end: the CLI as a
// child process, the signal sent once its handlers are installed (read from /proc/<pid>/status), then the files:
// a valid partial log.csv and summary.json marked partial, exit code 128 + signal; an interrupted sweep resumed
// with --resume gives sweep.csv and pareto.csv byte-identical to an uninterrupted sweep, without recomputing the
// runs it had finished; with --keep-logs every run the journal holds has its kept log, and the resumed sweep a log
// for every row.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/cli_process.hpp"
#include "support/csv_table.hpp"
#include "support/thesis_scenario.hpp"

namespace {

namespace fs = std::filesystem;
namespace test = holotrack::test;

// The child's mask of caught signals (SigCgt in /proc/<pid>/status) includes SIGINT and SIGTERM.
bool handlers_installed(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("SigCgt:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (SIGINT - 1) & 1) && (mask >> (SIGTERM - 1) & 1);
    }
  return false;
}

class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    // Thesis 4.5 on the ideal arm with the SQP (one method), long enough that a signal finds it running.
    std::ofstream(dir_ / "long.yaml") << test::thesis_4_5_scenario_head("long", "4000", false) +
                                             "plant:\n"
                                             "  type: ideal\n"
                                             "methods:\n"
                                             "  - name: sqp\n"
                                             "    type: sqp\n"
                                             "  - name: kc\n"
                                             "    type: kc\n";
  }

  // Runs the CLI in dir_; when signal > 0, sends it once the handlers are installed and `delay` has passed.
  int cli(const std::vector<std::string>& args, int signal = 0, std::chrono::milliseconds delay = {}) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (::chdir(dir_.c_str()) != 0) ::_exit(126);
      std::freopen((dir_ / "stdout.txt").c_str(), "w", stdout);
      std::freopen((dir_ / "stderr.txt").c_str(), "w", stderr);
      std::vector<char*> argv{const_cast<char*>(HOLOTRACK_CLI_PATH)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(HOLOTRACK_CLI_PATH, argv.data());
      ::_exit(127);
    }
    if (signal > 0) {
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (!handlers_installed(pid) && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      std::this_thread::sleep_for(delay);
      ::kill(pid, signal);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
  }

  const test::TempDirectory temp_{"holotrack_interrupt_test"};
  const fs::path dir_ = temp_.root();
};

TEST_F(Interrupt, RunStopsBetweenStepsAndWritesAValidPartialLogAndSummary) {
  for (const int signal : {SIGTERM, SIGINT}) {
    fs::remove_all(dir_ / "out");
    const int code = cli({"run", "long.yaml", "--out", "out"}, signal, std::chrono::milliseconds(300));
    ASSERT_EQ(code, 128 + signal) << test::read_file(dir_ / "stderr.txt");  // 143 for SIGTERM, 130 for SIGINT
    EXPECT_NE(test::read_file(dir_ / "stderr.txt").find("interrupted by"), std::string::npos);
    const auto summary = nlohmann::json::parse(test::read_file(dir_ / "out" / "summary.json"));
    EXPECT_EQ(summary["partial"], true);
    ASSERT_EQ(summary["methods"].size(), 1u) << "the second method must not start after the signal";
    const auto& method = summary["methods"][0];
    EXPECT_EQ(method["label"], "sqp");
    EXPECT_EQ(method["partial"], true);
    const int rows = method["rows"];
    EXPECT_GE(rows, 1);
    EXPECT_LT(rows, 80001);  // 4000 s / 0.05 s + 1 rows when complete
    // log.csv: the header and exactly the rows the summary counts, each with every field, ending in a newline.
    const std::string log = test::read_file(dir_ / "out" / "sqp" / "log.csv");
    ASSERT_FALSE(log.empty());
    EXPECT_EQ(log.back(), '\n');
    std::istringstream in(log);
    std::string line;
    std::getline(in, line);
    const auto fields = std::count(line.begin(), line.end(), ',');
    int count = 0;
    while (std::getline(in, line)) {
      ++count;
      ASSERT_EQ(std::count(line.begin(), line.end(), ','), fields) << "row " << count;
    }
    EXPECT_EQ(count, rows);
    EXPECT_FALSE(fs::exists(dir_ / "out" / "summary.json.tmp"));
  }
}

TEST_F(Interrupt, SweepResumesWithoutRecomputingAndMatchesAnUninterruptedSweep) {
  // 101 runs of 60 s (about 0.5 s in all on two cores; at 20 s the whole sweep once finished before the 100 ms signal).
  const std::vector<std::string> sweep{"sweep",    "long.yaml", "--method",           "sqp",    "--alpha",
                                       "0:0.01:1", "--set",     "task.duration_s=60", "--jobs", "2"};
  auto with_out = [&](const std::string& out, bool resume) {
    auto args = sweep;
    args.insert(args.end(), {"--out", out});
    if (resume) args.push_back("--resume");
    return args;
  };
  ASSERT_EQ(cli(with_out("whole", false)), 0) << test::read_file(dir_ / "stderr.txt");
  EXPECT_FALSE(fs::exists(dir_ / "whole" / "sweep.journal"));  // a complete sweep leaves no journal

  const int code = cli(with_out("cut", false), SIGINT, std::chrono::milliseconds(100));
  ASSERT_EQ(code, 130) << test::read_file(dir_ / "stderr.txt");
  const auto status = nlohmann::json::parse(test::read_file(dir_ / "cut" / "sweep_status.json"));
  EXPECT_EQ(status["partial"], true);
  const int done = status["runs_done"];
  EXPECT_LT(done, 101);
  ASSERT_TRUE(fs::exists(dir_ / "cut" / "sweep.journal"));

  ASSERT_EQ(cli(with_out("cut", true)), 0) << test::read_file(dir_ / "stderr.txt");
  const auto resumed = nlohmann::json::parse(test::read_file(dir_ / "cut" / "sweep_status.json"));
  EXPECT_EQ(resumed["partial"], false);
  EXPECT_EQ(resumed["runs_total"], 101);
  EXPECT_EQ(resumed["runs_resumed"], done);  // the finished runs were read back, not recomputed
  EXPECT_EQ(test::read_file(dir_ / "cut" / "sweep.csv"), test::read_file(dir_ / "whole" / "sweep.csv"));
  EXPECT_EQ(test::read_file(dir_ / "cut" / "pareto.csv"), test::read_file(dir_ / "whole" / "pareto.csv"));

  // A journal of another sweep is refused, naming the file (runs of 600 s, so that the signal finds the sweep running).
  auto longer = [&](bool resume) {
    auto args = with_out("cut2", resume);
    args[7] = "task.duration_s=600";
    return args;
  };
  ASSERT_EQ(cli(longer(false), SIGINT, std::chrono::milliseconds(200)), 130);
  ASSERT_TRUE(fs::exists(dir_ / "cut2" / "sweep.journal"));
  auto other = longer(true);
  other[5] = "0:0.1:1";
  EXPECT_EQ(cli(other), 2);
  EXPECT_NE(test::read_file(dir_ / "stderr.txt").find("sweep.journal"), std::string::npos)
      << test::read_file(dir_ / "stderr.txt");
}

// --keep-logs through an interruption: every run of the journal has its kept log.csv and summary.json (written
// before its journal line), the journal refuses a resume without the flag (it enters the fingerprint), and the
// resumed sweep keeps a log for every row of sweep.csv, each the run of that row (its metrics are the row's).
TEST_F(Interrupt, AResumedSweepWithKeptLogsHasTheLogOfEveryRun) {
  // 11 runs of 200 s (4001 rows, about 4 MB of log each): a few finish before the 100 ms signal.
  std::vector<std::string> sweep{
      "sweep",  "long.yaml", "--method",    "sqp",         "--alpha", "0:0.1:1", "--set", "task.duration_s=200",
      "--jobs", "2",         "--keep-logs", "--no-report", "--out",   "kept"};
  ASSERT_EQ(cli(sweep, SIGINT, std::chrono::milliseconds(100)), 130) << test::read_file(dir_ / "stderr.txt");
  const auto status = nlohmann::json::parse(test::read_file(dir_ / "kept" / "sweep_status.json"));
  ASSERT_EQ(status["partial"], true);
  const int done = status["runs_done"];
  ASSERT_LT(done, 11);
  // The journal's jobs (line 1 is its header; then "<job> ..."), each with both kept files.
  std::ifstream journal(dir_ / "kept" / "sweep.journal");
  std::string line;
  std::getline(journal, line);
  int journaled = 0;
  while (std::getline(journal, line)) {
    const int job = std::stoi(line.substr(0, line.find(' ')));
    const std::string alpha = job == 0 ? "0" : job == 10 ? "1" : "0." + std::to_string(job);  // i / 10, shortest
    const fs::path kept = dir_ / "kept" / "runs" / "sqp" / ("alpha_" + alpha);
    EXPECT_TRUE(fs::exists(kept / "log.csv") && fs::exists(kept / "summary.json")) << kept;
    ++journaled;
  }
  EXPECT_EQ(journaled, done);
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir_ / "kept" / "runs" / "index.json"))["runs"].size(),
            static_cast<std::size_t>(done));

  auto without = sweep;
  without.erase(without.begin() + 10);  // --keep-logs
  without.push_back("--resume");
  EXPECT_EQ(cli(without), 2);
  EXPECT_NE(test::read_file(dir_ / "stderr.txt").find("sweep.journal"), std::string::npos);

  sweep.push_back("--resume");
  ASSERT_EQ(cli(sweep), 0) << test::read_file(dir_ / "stderr.txt");
  const auto resumed = nlohmann::json::parse(test::read_file(dir_ / "kept" / "sweep_status.json"));
  EXPECT_EQ(resumed["partial"], false);
  EXPECT_EQ(resumed["runs_resumed"], done);
  const test::Csv rows = test::read_csv(dir_ / "kept" / "sweep.csv");
  const auto index = nlohmann::json::parse(test::read_file(dir_ / "kept" / "runs" / "index.json"))["runs"];
  ASSERT_EQ(rows.rows.size(), 11u);
  ASSERT_EQ(index.size(), 11u);
  for (std::size_t i = 0; i < 11; ++i) {
    const fs::path kept = dir_ / "kept" / index[i].get<std::string>();
    const std::string folder = kept.filename().string();
    ASSERT_EQ(folder.rfind("alpha_", 0), 0u) << folder;
    EXPECT_EQ(std::stod(folder.substr(6)), std::stod(rows.rows[i][rows.col("alpha")])) << folder;
    const auto summary = nlohmann::json::parse(test::read_file(kept / "summary.json"))["methods"][0];
    // sweep.csv prints the metrics with %.17g: the same doubles as the kept summary's.
    EXPECT_EQ(summary["W_b"].get<double>(), std::stod(rows.rows[i][rows.col("W_b")])) << kept;
    EXPECT_EQ(summary["W_r"].get<double>(), std::stod(rows.rows[i][rows.col("W_r")])) << kept;
    EXPECT_EQ(test::read_csv(kept / "log.csv").rows.size(), 4001u) << kept;
  }
}

}  // namespace
