// `holotrack sweep` as a subprocess: sweep.csv's rows, pareto.csv against a brute-force dominance check over
// sweep.csv, results independent of --jobs, and the exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_process.hpp"
#include "support/csv_table.hpp"
#include "support/thesis_scenario.hpp"

namespace {

namespace fs = std::filesystem;
namespace test = holotrack::test;

using Table = test::Csv;
const auto parse = test::parse_csv;

class SweepCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    // A CLI whose `sweep --help` fails is broken: every test of the fixture fails (a fatal failure in SetUp).
    ASSERT_EQ(cli("sweep --help"), 0) << "`holotrack sweep --help` failed: " << err();
    std::ofstream(dir_ / "short.yaml") << test::short_offset_kc_sqp_scenario("short");
  }

  int cli(const std::string& args) { return test::run_cli(dir_, args).code; }
  std::string err() const { return test::read_file(dir_ / "stderr.txt"); }

  const test::TempDirectory temp_{"holotrack_sweep_test"};
  const fs::path dir_ = temp_.root();
};

TEST_F(SweepCommand, ParetoCsvIsTheNonDominatedFeasibleSetOfSweepCsv) {
  ASSERT_EQ(cli("sweep short.yaml --alpha 0:0.25:1 --kb 0,100 --kr 0,10 --jobs 2 --out two"), 0) << err();
  const Table sweep = parse(test::read_file(dir_ / "two" / "sweep.csv"));
  const Table pareto = parse(test::read_file(dir_ / "two" / "pareto.csv"));
  ASSERT_EQ(sweep.rows.size(), 5u + 4u);  // 5 alphas for the sqp block, 2 x 2 gains for the kc block
  for (const char* name : {"label", "kind", "alpha", "k_b", "k_r", "W_b", "W_r", "ise_x", "iae_y", "itae_z", "itse_x",
                           "l2_y", "max_abs_error_m", "max_abs_vc_error", "feasible", "n_solved", "n_infeasible"})
    EXPECT_LT(sweep.col(name), sweep.header.size()) << name;
  const std::size_t label = sweep.col("label"), alpha = sweep.col("alpha"), kb = sweep.col("k_b"),
                    wb = sweep.col("W_b"), wr = sweep.col("W_r"), feasible = sweep.col("feasible");
  EXPECT_EQ(sweep.rows[0][label], "kc");  // the blocks in file order, each block's grid in order
  EXPECT_EQ(sweep.rows[2][kb], "100");
  EXPECT_EQ(sweep.rows[4][label], "sqp");
  EXPECT_EQ(sweep.rows[7][alpha], "0.75");
  // Brute force of eq 3.72 (maximising W_b and W_r) over the feasible rows of each label.
  std::vector<std::vector<std::string>> expected;
  for (const auto& r : sweep.rows) {
    if (r[feasible] != "1") continue;
    bool dominated = false;
    for (const auto& q : sweep.rows) {
      if (q[feasible] != "1" || q[label] != r[label]) continue;
      const double bi = std::stod(r[wb]), ri = std::stod(r[wr]), bj = std::stod(q[wb]), rj = std::stod(q[wr]);
      dominated = dominated || (bj >= bi && rj >= ri && (bj > bi || rj > ri));
    }
    if (!dominated) expected.push_back(r);
  }
  std::vector<std::vector<std::string>> got;
  ASSERT_EQ(pareto.header.back(), "pareto_overall");
  for (auto r : pareto.rows) {
    r.pop_back();
    got.push_back(r);
  }
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, expected);

  // One thread gives the same files byte for byte (no timing in them).
  ASSERT_EQ(cli("sweep short.yaml --alpha 0:0.25:1 --kb 0,100 --kr 0,10 --jobs 1 --out one"), 0) << err();
  EXPECT_EQ(test::read_file(dir_ / "one" / "sweep.csv"), test::read_file(dir_ / "two" / "sweep.csv"));
  EXPECT_EQ(test::read_file(dir_ / "one" / "pareto.csv"), test::read_file(dir_ / "two" / "pareto.csv"));
}

TEST_F(SweepCommand, FeasibilityBoundDecidesWhichRunsCount) {
  // A bound no run meets leaves every row infeasible and the Pareto file with its header only.
  ASSERT_EQ(cli("sweep short.yaml --method kc --kb 0,100 --feasible-error-mm 1e-9 --out strict"), 0) << err();
  const Table sweep = parse(test::read_file(dir_ / "strict" / "sweep.csv"));
  ASSERT_EQ(sweep.rows.size(), 2u);
  for (const auto& r : sweep.rows) {
    EXPECT_EQ(r[sweep.col("feasible")], "0");
    EXPECT_EQ(r[sweep.col("rejected_by")], "error");  // the test the run failed
  }
  EXPECT_TRUE(parse(test::read_file(dir_ / "strict" / "pareto.csv")).rows.empty());
}

TEST_F(SweepCommand, TheThesisRuleJudgesOnlyItsWindow) {
  // The same impossible bound under the thesis rule with a window that starts after the 1.5 s run: refused, naming
  // the option. With the window [0.5, 1.0] s and a bound met only outside the start-up, the runs the strict rule
  // rejects for the error are feasible, and every row says which test it failed (empty when feasible).
  EXPECT_EQ(cli("sweep short.yaml --method kc --kb 0 --feasible thesis --feasible-error-mm 1e-9 --out none"), 2);
  EXPECT_NE(err().find("--feasible-start-s"), std::string::npos) << err();
  const std::string grid = "sweep short.yaml --method sqp --alpha 0:0.5:1 --feasible-error-mm 3 ";
  ASSERT_EQ(cli(grid + "--out strict"), 0) << err();
  ASSERT_EQ(cli(grid + "--feasible thesis --feasible-start-s 0.5 --feasible-end-s 0.5 --feasible-vc 1 --out thesis"), 0)
      << err();
  EXPECT_NE(test::read_file(dir_ / "stdout.txt").find("thesis: from 0.5 s"), std::string::npos);
  const Table strict = parse(test::read_file(dir_ / "strict" / "sweep.csv"));
  const Table thesis = parse(test::read_file(dir_ / "thesis" / "sweep.csv"));
  ASSERT_EQ(strict.rows.size(), 3u);
  ASSERT_EQ(thesis.rows.size(), 3u);
  int more = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    for (const Table* t : {&strict, &thesis})
      EXPECT_EQ(t->rows[i][t->col("rejected_by")].empty(), t->rows[i][t->col("feasible")] == "1") << i;
    // The metrics are the rule's inputs, not its outcome: identical under both rules.
    EXPECT_EQ(strict.rows[i][strict.col("W_r")], thesis.rows[i][thesis.col("W_r")]);
    more += strict.rows[i][strict.col("feasible")] == "0" && thesis.rows[i][thesis.col("feasible")] == "1";
  }
  EXPECT_GE(more, 1) << "the SQP's start-up error (over 3 mm in the first 0.5 s) must be what the strict rule rejects";
}

TEST_F(SweepCommand, UserErrorsExitWithTwo) {
  for (const std::string args :
       {"sweep short.yaml", "sweep short.yaml --alpha 1:0:2", "sweep short.yaml --alpha 0,1.5",
        "sweep short.yaml --alpha 0.5 --method nope", "sweep short.yaml --alpha 0.5 --jobs 0"}) {
    EXPECT_EQ(cli(args), 2) << args << "\n" << err();
    EXPECT_EQ(err().rfind("holotrack: ", 0), 0u) << args << "\n" << err();
  }
}

}  // namespace
