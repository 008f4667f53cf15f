// `holotrack map` as a subprocess (thesis 4.3's Figures 4.10-4.11): map.csv over a grid of two joints against the
// closed form of the thesis' claim w_b = w_max abs(sin 2 theta_3), independent of theta_2, and against `holotrack kin`
// at grid points; the figures it draws, and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_process.hpp"

namespace {

namespace fs = std::filesystem;
namespace test = holotrack::test;

std::vector<std::vector<double>> rows_of(const std::string& text, std::string& header) {
  std::stringstream in(text);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

class MapCommand : public ::testing::Test {
 protected:
  int cli(const std::string& args) { return test::run_cli(dir_, args).code; }
  std::string err() const { return test::read_file(dir_ / "stderr.txt"); }
  const std::string scenario = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml";
  const test::TempDirectory temp_{"holotrack_map_test"};
  const fs::path dir_ = temp_.root();
};

TEST_F(MapCommand, WbOverTheta2Theta3IsWmaxAbsSin2Theta3AndEveryIndexMatchesKin) {
  // Theta_3 over [0, pi/2] on 9 points puts one at pi/4, the peak: w_max from the map itself, the shape from the
  // closed form. Values are printed to 9 digits: 1e-8 relative.
  ASSERT_EQ(cli("map " + scenario + " --x 2 --y 3:0:pi/2 --steps 9 --no-report --out m"), 0) << err();
  std::string header;
  const auto rows = rows_of(test::read_file(dir_ / "m" / "map.csv"), header);
  EXPECT_EQ(header, "theta_2_rad,theta_3_rad,w,w_b,w_r");
  ASSERT_EQ(rows.size(), 81u);
  double w_max = 0.0;
  for (const auto& r : rows)
    if (std::abs(r[1] - std::numbers::pi / 4) < 1e-9) w_max = r[3];
  ASSERT_GT(w_max, 1e-4);
  for (const auto& r : rows)
    EXPECT_NEAR(r[3], w_max * std::abs(std::sin(2.0 * r[1])), 1e-8 * w_max + 1e-15) << r[0] << " " << r[1];
  // w and w_r at three grid points against `holotrack kin` at the same angles (Table 4.2's start, joints 2 and 3
  // set): the grid's joints are the ones named, in the order written. (w_r, eq 2.69, depends on joints 1..b through
  // the constrained combination Z as well: the thesis' notation w_r(theta_5,7) holds to a few per cent only.)
  for (const std::size_t k : {std::size_t{0}, std::size_t{40}, std::size_t{77}}) {
    const auto& r = rows[k];
    char q[200];
    std::snprintf(q, sizeof q, "--q=pi/6,%.9g,%.9g,pi/4,-pi/3,pi/4,0", r[0], r[1]);
    ASSERT_EQ(cli("kin " + scenario + " " + q + " --json"), 0) << err();
    const std::string json = test::read_file(dir_ / "stdout.txt");
    auto field = [&](const std::string& key) {
      const auto at = json.find("\"" + key + "\":");
      return std::stod(json.substr(at + key.size() + 3));
    };
    EXPECT_NEAR(r[2], field("w"), 1e-8 * field("w")) << k;
    EXPECT_NEAR(r[4], field("w_r"), 1e-8 * field("w_r")) << k;
  }
}

TEST_F(MapCommand, DrawsOneFigurePerIndexAndRefusesBadAxes) {
  ASSERT_EQ(cli("map " + scenario + " --x 5 --y 6 --steps 11 --out r"), 0) << err();
  ASSERT_TRUE(fs::exists(dir_ / "r" / "map.csv"));
  if (fs::exists(dir_ / "r" / "report.html")) {  // the report needs Debian's matplotlib
    for (const char* name : {"map_w", "map_w_b", "map_w_r"})
      EXPECT_TRUE(fs::exists(dir_ / "r" / "figures" / (std::string(name) + ".png")));
  }
  for (const std::string args : {" --x 9 --y 3", " --x 2 --y 2", " --x 2:1:0 --y 3", " --x 2 --y 3 --steps 1"}) {
    EXPECT_EQ(cli("map " + scenario + args + " --no-report --out bad"), 2) << args;
    EXPECT_EQ(err().rfind("holotrack: ", 0), 0u) << args << "\n" << err();
    EXPECT_FALSE(fs::exists(dir_ / "bad" / "map.csv")) << args;
  }
  EXPECT_NE((cli("map " + scenario + " --x 9 --y 3 --no-report --out bad"), err().find("--x")), std::string::npos)
      << err();
}

}  // namespace
