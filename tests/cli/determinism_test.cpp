// Determinism end to end (docs/reliability.md): the same scenario and seed give byte-identical log.csv on
// repeated `holotrack run`s, but for its solve_us column (the wall-clock time of each step, by nature not
// reproducible; blanked before comparing) (a kinematic plant with angle noise, latency and quantisation, so
// that the seed matters), and `holotrack sweep` gives byte-identical sweep.csv and pareto.csv with --jobs 1, 2, 3.
// A different seed changes log.csv (the comparison can see a difference).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_process.hpp"
#include "support/thesis_scenario.hpp"

namespace {

namespace fs = std::filesystem;
namespace test = holotrack::test;

// The CSV text with every cell of the column `name` emptied.
std::string without_column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line, out;
  long column = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ss(line);
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (column < 0)
      for (std::size_t c = 0; c < cells.size(); ++c)
        if (cells[c] == name) column = static_cast<long>(c);
    if (column >= 0 && static_cast<std::size_t>(column) < cells.size() && out.size() > 0) cells[column].clear();
    for (std::size_t c = 0; c < cells.size(); ++c) out += (c ? "," : "") + cells[c];
    out += '\n';
  }
  EXPECT_GE(column, 0) << name;
  return out;
}

class Determinism : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_ / "noisy.yaml") << test::thesis_4_5_scenario_head("noisy", "4", false) +
                                              "plant:\n"
                                              "  type: kinematic\n"
                                              "  bandwidth_hz: 10\n"
                                              "  substeps: 4\n"
                                              "  latency_s: 0.01\n"
                                              "  encoder_resolution_rad: 3.835e-4\n"
                                              "  angle_noise_rad: 1e-3\n"
                                              "  position_disturbance_m: 0.005\n"
                                              "  seed: 7\n"
                                              "methods:\n"
                                              "  - {name: kc, type: kc, k_b: 5, k_r: 10}\n"
                                              "  - {name: qp, type: qp, alpha_b: 0.5, alpha_r: 0.5}\n"
                                              "  - {name: sqp, type: sqp, alpha: 0.5}\n";
  }

  int cli(const std::string& args) { return test::run_cli(dir_, args).code; }

  const test::TempDirectory temp_{"holotrack_determinism_test"};
  const fs::path dir_ = temp_.root();
};

TEST_F(Determinism, RepeatedRunsGiveByteIdenticalLogs) {
  ASSERT_EQ(cli("run noisy.yaml --out a"), 0);
  ASSERT_EQ(cli("run noisy.yaml --out b"), 0);
  ASSERT_EQ(cli("run noisy.yaml --out c --set plant.seed=8"), 0);
  for (const char* method : {"kc", "qp", "sqp"}) {
    const std::string a = without_column(test::read_file(dir_ / "a" / method / "log.csv"), "solve_us");
    ASSERT_GT(a.size(), 1000u) << method;
    EXPECT_EQ(a, without_column(test::read_file(dir_ / "b" / method / "log.csv"), "solve_us")) << method;
    EXPECT_NE(a, without_column(test::read_file(dir_ / "c" / method / "log.csv"), "solve_us"))
        << method << ": the seed must reach the log";
  }
}

TEST_F(Determinism, SweepOutputsDoNotDependOnTheJobCount) {
  const std::string sweep = "sweep noisy.yaml --method sqp --alpha 0:0.125:1 --method kc --kb 0,5,500 --kr 0,10 ";
  ASSERT_EQ(cli(sweep + "--jobs 1 --out j1"), 0);
  for (const char* jobs : {"2", "3"}) {
    const std::string out = std::string("j") + jobs;
    ASSERT_EQ(cli(sweep + "--jobs " + jobs + " --out " + out), 0);
    EXPECT_EQ(test::read_file(dir_ / "j1" / "sweep.csv"), test::read_file(dir_ / out / "sweep.csv"))
        << "--jobs " << jobs;
    EXPECT_EQ(test::read_file(dir_ / "j1" / "pareto.csv"), test::read_file(dir_ / out / "pareto.csv"))
        << "--jobs " << jobs;
  }
  EXPECT_FALSE(test::read_file(dir_ / "j1" / "sweep.csv").empty());
}

}  // namespace
