// A run of a study is a function of (grid point, seed): the same row from any chunking, in any order, on any thread;
// its draws lie in the declared distributions, are shared across grid points (common_plants) or not; and the CLI's
// outputs do not depend on --jobs or on a resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <thread>

#include "holotrack/analysis/study.hpp"
#include "holotrack/io/study_file.hpp"
#include "holotrack/io/study_outputs.hpp"
#include "holotrack/sim/run.hpp"
#include "support/cli_process.hpp"

namespace holotrack::analysis {
namespace {

const std::string kScenario = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml";

std::string study_text(int chunk_runs, bool common = true) {
  return "scenario: " + kScenario +
         "\nmethod: sqp_a090\nset: [task.duration_s=1.5]\nalpha: 0.2:0.3:0.8\nseeds: 3\nchunk_runs: " +
         std::to_string(chunk_runs) + "\ncommon_plants: " + (common ? "true" : "false") +
         "\nplant:\n  latency_s: {uniform: [0, 0.02]}\n  position_disturbance_m: {uniform: [0.002, 0.006]}\n"
         "  encoder_resolution_rad: {choice: [0, 3.835e-4]}\n  angle_noise_rad: {normal: [1e-4, 5e-5]}\n"
         "  start_radius_rad: 0.05\n";
}

// The rows of every chunk, computed in `order`.
std::string rows_of(const Study& study, const std::vector<std::size_t>& order) {
  std::vector<std::string> bodies(study.chunks());
  for (const std::size_t k : order) bodies[k] = *complete_chunk_rows(study, k, run_study_chunk(study, k));
  std::string all;
  for (const auto& b : bodies) all += b;
  return all;
}

TEST(StudyDeterminism, SameRowsFromAnyChunkingOrderAndThread) {
  test::TempDirectory dir;
  const Study by_two = io::load_study(dir.write("two.yaml", study_text(2)));
  const Study by_five = io::load_study(dir.write("five.yaml", study_text(5)));
  ASSERT_EQ(by_two.runs(), 9u);
  ASSERT_EQ(by_two.chunks(), 5u);
  ASSERT_EQ(by_five.chunks(), 2u);
  const std::string forward = rows_of(by_two, {0, 1, 2, 3, 4});
  EXPECT_EQ(rows_of(by_two, {4, 2, 0, 3, 1}), forward);
  EXPECT_EQ(rows_of(by_five, {1, 0}), forward);
  // Two chunks on two threads at once, and one run alone.
  std::string a, b;
  std::thread other([&] { a = run_study_chunk(by_five, 0); });
  b = run_study_chunk(by_five, 1);
  other.join();
  EXPECT_EQ(*complete_chunk_rows(by_five, 0, a) + *complete_chunk_rows(by_five, 1, b), forward);
  const StudyRun alone = run_study_run(by_two, 7);
  std::istringstream lines(forward);
  std::string line;
  for (int i = 0; i <= 7; ++i) std::getline(lines, line);
  EXPECT_EQ(study_run_row(alone, "base", by_two.alpha_of(alone.point)), line);
  EXPECT_EQ(std::count(forward.begin(), forward.end(), '\n'), 9);
}

TEST(StudyDeterminism, TheArmsErrorsAreDrawnAndReachTheArm) {
  // plant.link_error_m and joint_offset_rad draw the arm's kinematic errors per seed: in their ranges, the same arm
  // at every grid point of a seed (common plants: the same plant seed and standard deviations), and a run's
  // tracking error without the offset differs from the same run with the errors set to 0 (the arm is not the model).
  test::TempDirectory dir;
  const Study study = io::load_study(dir.write(
      "arm.yaml",
      study_text(2) + "  link_error_m: {uniform: [0.0005, 0.002]}\n  joint_offset_rad: {choice: [0, 1e-3]}\n"));
  for (std::size_t r = 0; r < study.runs(); ++r) {
    const PreparedRun p = prepare_run(study, r);
    EXPECT_GE(p.record.link_error_m, 0.0005);
    EXPECT_LE(p.record.link_error_m, 0.002);
    EXPECT_TRUE(p.record.joint_offset_rad == 0.0 || p.record.joint_offset_rad == 1e-3);
    EXPECT_EQ(p.scenario.plant.link_error_m, p.record.link_error_m);
    const PreparedRun first_point = prepare_run(study, r % 3);
    EXPECT_EQ(p.scenario.plant.link_error_m, first_point.scenario.plant.link_error_m);
    EXPECT_EQ(p.scenario.plant.joint_offset_rad, first_point.scenario.plant.joint_offset_rad);
    EXPECT_EQ(p.scenario.plant.seed, first_point.scenario.plant.seed);
  }
  const StudyRun with_errors = run_study_run(study, 4);
  PreparedRun without = prepare_run(study, 4);
  without.scenario.plant.link_error_m = without.scenario.plant.joint_offset_rad = 0.0;
  const Metrics perfect =
      compute_metrics(sim::run(without.scenario, without.method, sim::default_controller_factory()));
  EXPECT_NE(with_errors.metrics.max_abs_error_without_offset_m, perfect.max_abs_error_without_offset_m);
  EXPECT_NE(with_errors.metrics.max_abs_drift, perfect.max_abs_drift);
  // The row carries the draws and the drift metric in the header's columns.
  const std::string row = study_run_row(with_errors, "base", study.alpha_of(with_errors.point));
  std::vector<std::string> names, cells;
  std::stringstream header(study_runs_header()), line(row);
  for (std::string c; std::getline(header, c, ',');) names.push_back(c);
  for (std::string c; std::getline(line, c, ',');) cells.push_back(c);
  ASSERT_EQ(names.size(), cells.size());
  const auto cell = [&](const std::string& name) {
    return std::stod(cells[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())]);
  };
  EXPECT_EQ(cell("link_error_m"), with_errors.link_error_m);
  EXPECT_EQ(cell("joint_offset_rad"), with_errors.joint_offset_rad);
  EXPECT_EQ(cell("max_drift"), with_errors.metrics.max_abs_drift);
}

TEST(StudyDeterminism, DrawsLieInTheirDistributionsAndArePairedAcrossPoints) {
  test::TempDirectory dir;
  const Study common = io::load_study(dir.write("common.yaml", study_text(2, true)));
  const Study apart = io::load_study(dir.write("apart.yaml", study_text(2, false)));
  std::vector<double> latencies;
  for (std::size_t r = 0; r < common.runs(); ++r) {
    const PreparedRun p = prepare_run(common, r);
    const StudyRun& d = p.record;
    EXPECT_GE(d.latency_s, 0.0);
    EXPECT_LE(d.latency_s, 0.02);
    EXPECT_GE(d.position_disturbance_m, 0.002);
    EXPECT_LE(d.position_disturbance_m, 0.006);
    EXPECT_TRUE(d.encoder_resolution_rad == 0.0 || d.encoder_resolution_rad == 3.835e-4);
    EXPECT_GE(d.angle_noise_rad, 0.0);
    EXPECT_LE(d.start_offset_rad, 0.05 + 1e-15);  // the ball's radius (rounding of the norm only)
    EXPECT_EQ(p.scenario.plant.latency_s, d.latency_s);
    EXPECT_EQ(p.method.sqp.alpha, common.alpha_of(d.point));
    // Seed s draws the same plant at every grid point with common plants, another one at each point without.
    const PreparedRun first_point = prepare_run(common, r % 3);
    EXPECT_EQ(d.latency_s, first_point.record.latency_s);
    EXPECT_EQ(p.scenario.start_q, first_point.scenario.start_q);
    if (r >= 3) {
      EXPECT_NE(prepare_run(apart, r).record.latency_s, prepare_run(apart, r % 3).record.latency_s);
    }
    latencies.push_back(d.latency_s);
  }
  std::sort(latencies.begin(), latencies.end());
  EXPECT_LT(latencies.front(), latencies.back());  // the seeds draw different plants
}

TEST(StudyDeterminism, CliOutputsDoNotDependOnJobsOrAResume) {
  test::TempDirectory dir;
  const std::string study = dir.write("s.yaml", study_text(2));
  ASSERT_EQ(test::run_cli(dir.root(), "study s.yaml --out one --jobs 1").code, 0);
  const auto two = test::run_cli(dir.root(), "study s.yaml --out two --jobs 2");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_NE(two.out.find("3 grid points x 3 seeds = 9 runs"), std::string::npos) << two.out;
  const std::string runs = test::read_file(dir.root() / "one" / "runs.csv");
  const std::string summary = test::read_file(dir.root() / "one" / "summary.csv");
  EXPECT_EQ(test::read_file(dir.root() / "two" / "runs.csv"), runs);
  EXPECT_EQ(test::read_file(dir.root() / "two" / "summary.csv"), summary);
  // A chunk lost or cut short is recomputed by --resume.
  std::filesystem::remove(dir.root() / "two" / "chunks" / "chunk_000003.csv");
  {
    std::ofstream cut(dir.root() / "two" / "chunks" / "chunk_000001.csv", std::ios::trunc);
    cut << "# holotrack-study-chunk";
  }
  const auto resumed = test::run_cli(dir.root(), "study s.yaml --out two --jobs 2 --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(test::read_file(dir.root() / "two" / "runs.csv"), runs);
  EXPECT_EQ(test::read_file(dir.root() / "two" / "summary.csv"), summary);
  // runs.csv: the JSON header, the CSV header, 9 rows; summary.csv: a header and 3 points.
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 11);
  EXPECT_EQ(runs.rfind("# {", 0), 0u);
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 4);
  // Each summary column is of the runs.csv column of its name: mean_<metric> of a point is the plain mean of that
  // column over the point's rows (to 1e-12 relative: the same sum, in the same order or not).
  const auto table = [](const std::string& text, std::size_t skip) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    for (std::size_t i = 0; std::getline(in, line); ++i) {
      if (i < skip) continue;
      std::vector<std::string> cells;
      std::stringstream cut(line);
      for (std::string c; std::getline(cut, c, ',');) cells.push_back(c);
      rows.push_back(cells);
    }
    return rows;
  };
  const auto run_rows = table(runs, 1), point_rows = table(summary, 0);
  const auto column = [](const std::vector<std::string>& header, const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (const char* metric : io::kStudyMetrics) {
    const std::size_t in_runs = column(run_rows[0], metric),
                      in_summary = column(point_rows[0], "mean_" + std::string(metric));
    ASSERT_LT(in_runs, run_rows[0].size()) << metric;
    ASSERT_LT(in_summary, point_rows[0].size()) << metric;
    for (std::size_t p = 1; p < point_rows.size(); ++p) {
      double sum = 0;
      int n = 0;
      for (std::size_t r = 1; r < run_rows.size(); ++r)
        if (std::stoul(run_rows[r][1]) == p - 1) sum += std::stod(run_rows[r][in_runs]), ++n;
      const double mean = std::stod(point_rows[p][in_summary]);
      EXPECT_NEAR(mean, sum / n, 1e-12 * std::max(1.0, std::abs(mean))) << metric << " point " << p - 1;
    }
  }
}

}  // namespace
}  // namespace holotrack::analysis
