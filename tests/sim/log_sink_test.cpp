// The loop's rows into sinks: the running metrics (analysis::MetricsSink) against the whole-array formulas
// (sim/whole_array_metrics.hpp) and Eigen's own reductions, bit for bit; the streamed log.csv (io::CsvLogStream)
// against write_log_csv of the same rows kept in memory, byte for byte; a stopped run and an abandoned stream.
// Every comparison is exact (EXPECT_EQ on doubles): the running sums add in Eigen's order, so no tolerance applies.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <random>

#include "holotrack/analysis/running_metrics.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/io/csv_log_stream.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"
#include "sim/whole_array_metrics.hpp"
#include "support/cli_process.hpp"

namespace holotrack {
namespace {

std::string example(const std::string& name) { return std::string(HOLOTRACK_SOURCE_DIR) + "/examples/" + name; }

// Values of every sign and of magnitudes 1e-12 .. 1e3, so that the order of the additions shows in the last bits.
Eigen::VectorXd wide_values(std::mt19937& rng, Eigen::Index n) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-12.0, 3.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = mantissa(rng) * std::pow(10.0, exponent(rng));
  return v;
}

TEST(PacketOrderSum, EqualsEigensSumAndSquaredNormBitForBit) {
  std::mt19937 rng(11);
  std::vector<Eigen::Index> sizes;
  for (Eigen::Index n = 0; n <= 67; ++n) sizes.push_back(n);
  for (const Eigen::Index n : {1000, 4097, 100003}) sizes.push_back(n);
  int order_mattered = 0;  // sizes where adding in index order gives other bits: the test can see the order
  for (const Eigen::Index n : sizes) {
    const Eigen::VectorXd v = wide_values(rng, n);
    analysis::PacketOrderSum sum, squares;
    double in_order = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      sum.add(v[i]);
      squares.add(v[i] * v[i]);
      in_order += v[i];
    }
    EXPECT_EQ(sum.value(), v.sum()) << n;
    EXPECT_EQ(squares.value(), v.squaredNorm()) << n;
    order_mattered += in_order != v.sum() ? 1 : 0;
  }
  if (analysis::PacketOrderSum::kPacket > 1) {
    EXPECT_GT(order_mattered, 3);
  }
  // A column-major matrix, and the difference of two column blocks (the command changes of MetricsSink).
  const Eigen::Index rows = 7, cols = 1001;
  Eigen::MatrixXd u = Eigen::Map<const Eigen::MatrixXd>(wide_values(rng, rows * cols).data(), rows, cols);
  analysis::PacketOrderSum matrix, change;
  for (Eigen::Index k = 0; k < cols; ++k)
    for (Eigen::Index i = 0; i < rows; ++i) {
      matrix.add(u(i, k) * u(i, k));
      if (k > 0) change.add((u(i, k) - u(i, k - 1)) * (u(i, k) - u(i, k - 1)));
    }
  EXPECT_EQ(matrix.value(), u.squaredNorm());
  EXPECT_EQ(change.value(), (u.rightCols(cols - 1) - u.leftCols(cols - 1)).squaredNorm());
}

TEST(SolveTimeStats, SelectionEqualsSorting) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> ticks(0, 40);  // few distinct values: ties at the ranks
  std::uniform_real_distribution<double> wide(-3.0, 1e4);
  for (int n = 1; n <= 300; n += (n < 20 ? 1 : 37)) {
    for (const bool ties : {true, false}) {
      Eigen::VectorXd v(n);
      analysis::MemorySamples samples;
      for (int i = 0; i < n; ++i) {
        v[i] = ties ? 0.125 * ticks(rng) : wide(rng);
        samples.add(v[i]);
      }
      const analysis::SolveTimeStats sorted = analysis::solve_time_stats(Eigen::Ref<const Eigen::VectorXd>(v));
      const analysis::SolveTimeStats selected = analysis::solve_time_stats(samples);
      EXPECT_EQ(selected.median_us, sorted.median_us) << n;
      EXPECT_EQ(selected.p99_us, sorted.p99_us) << n;
      EXPECT_EQ(selected.max_us, sorted.max_us) << n;
    }
  }
}

// Examples covering every metric: constraints and drift, RCM, full pose, obstacles, two constraints, the noisy plant.
TEST(MetricsSink, EqualsTheWholeArrayFormulasOnTheExamples) {
  for (const char* name : {"thesis/scleronomic_experiment.yaml", "rcm_trocar.yaml", "full_pose.yaml", "obstacle.yaml",
                           "two_constraints.yaml", "constraint_feedback.yaml"}) {
    const io::Scenario s = io::load_scenario(example(name), {{"task.duration_s", "3"}});
    for (const auto& method : s.methods) {
      const sim::Log log = sim::run(s, method, sim::default_controller_factory());
      test::expect_same_metrics(analysis::compute_metrics(log), test::whole_array_metrics(log),
                                std::string(name) + " " + method.label);
    }
  }
}

// One run into memory, a stream with small chunks (many writes) and the running metrics at once.
TEST(CsvLogStream, WritesWhatWriteLogCsvWritesForTheSameRows) {
  test::TempDirectory dir("holotrack_stream");
  const io::Scenario s = io::load_scenario(example("full_pose.yaml"), {{"task.duration_s", "4"}});
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{4096}, io::CsvLogStream::kDefaultChunkBytes}) {
    const std::string path = dir.path("log_" + std::to_string(chunk) + ".csv");
    sim::LogRecorder recorder;
    io::CsvLogStream csv(path, chunk);
    analysis::MetricsSink metrics;
    sim::LogSinks sinks({&recorder, &csv, &metrics});
    const int rows = sim::run(s, s.methods.back(), sim::default_controller_factory(), sinks);
    const sim::Log& log = recorder.log();
    EXPECT_EQ(rows, log.rows());
    std::ostringstream text;
    io::write_log_csv(log, text);
    EXPECT_EQ(test::read_file(path), text.str()) << chunk;
    EXPECT_EQ(csv.bytes_written(), static_cast<std::int64_t>(text.str().size()));
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    test::expect_same_metrics(metrics.metrics(), test::whole_array_metrics(log), "chunk " + std::to_string(chunk));
  }
}

TEST(CsvLogStream, AStoppedRunKeepsItsCompleteRowsAndItsMetricsCoverOnlyThose) {
  test::TempDirectory dir("holotrack_stream");
  const io::Scenario s = io::load_scenario(example("thesis/scleronomic_experiment.yaml"), {{"task.duration_s", "10"}});
  std::atomic<bool> stop{false};
  const int stop_after = 57;
  sim::LogRecorder recorder;
  io::CsvLogStream csv(dir.path("log.csv"), 1000);
  analysis::MetricsSink metrics;
  sim::LogSinks sinks({&recorder, &csv, &metrics});
  const int rows = sim::run(
      s, s.methods.front(), sim::default_controller_factory(), sinks, [&](int done, int) { stop = done >= stop_after; },
      &stop);
  ASSERT_EQ(rows, stop_after);
  const sim::Log& log = recorder.log();
  EXPECT_TRUE(log.partial);
  ASSERT_EQ(log.rows(), stop_after);
  EXPECT_EQ(log.drift.cols(), stop_after);  // every column cut, the drift's too
  std::ostringstream text;
  io::write_log_csv(log, text);
  EXPECT_EQ(test::read_file(dir.path("log.csv")), text.str());
  test::expect_same_metrics(metrics.metrics(), test::whole_array_metrics(log), "stopped");
  EXPECT_EQ(analysis::compute_metrics(log).rms_drift, metrics.metrics().rms_drift);
}

TEST(CsvLogStream, ADestroyedStreamLeavesNoFile) {
  test::TempDirectory dir("holotrack_stream");
  const io::Scenario s = io::load_scenario(example("thesis/scleronomic_experiment.yaml"), {{"task.duration_s", "1"}});
  const task::TrackingProblem problem = s.problem_for(s.methods.front());
  const sim::LogHeader header = sim::log_header(problem, s.duration_s);
  const std::string path = dir.path("log.csv");
  {
    io::CsvLogStream csv(path, 10);
    csv.begin(header);
    sim::LogRow row(header);
    for (int k = 0; k < 5; ++k) csv.record(row);
    EXPECT_TRUE(std::filesystem::exists(path + ".tmp"));
    EXPECT_GT(std::filesystem::file_size(path + ".tmp"), 0u);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(LogHeader, RefusesARowCountBeyondAnIntNamingTheDuration) {
  const io::Scenario s = io::load_scenario(example("thesis/scleronomic_experiment.yaml"));
  const task::TrackingProblem problem = s.problem_for(s.methods.front());
  EXPECT_EQ(sim::log_header(problem, 40.0).rows, 801);  // 40 s / 0.05 s + 1
  // 2^31 - 1 rows is the most: (2^31 - 2) T is the last duration that fits.
  const double most_s = (2147483647.0 - 1.0) * problem.period_s;
  EXPECT_EQ(sim::row_count_wide(most_s, problem.period_s), 2147483647);
  EXPECT_EQ(sim::row_count_wide(most_s + problem.period_s, problem.period_s), 2147483648);
  try {
    sim::log_header(problem, 1e9);
    FAIL() << "expected holotrack::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "duration_s");
    EXPECT_NE(std::string(e.what()).find("got 20000000001"), std::string::npos) << e.what();
  }
}

TEST(MaxLogCsvRowBytes, BoundsEveryRowWritten) {
  const io::Scenario s = io::load_scenario(example("full_pose.yaml"), {{"task.duration_s", "3"}});
  const sim::Log log = sim::run(s, s.methods.front(), sim::default_controller_factory());
  const sim::LogHeader header = sim::header_of(log);
  const std::int64_t bound = io::max_log_csv_row_bytes(header);
  sim::LogRow row(header);
  for (int k = 0; k < log.rows(); ++k) {
    sim::read_row(log, k, row);
    std::string line;
    io::append_log_csv_row(line, header, row);
    ASSERT_LE(static_cast<std::int64_t>(line.size()), bound) << k;
  }
  // The bound is reached by a row of numbers at their longest (negative, 17 digits, a 3-digit exponent).
  row.t_s = -1.2345678901234567e-300;
  for (double* x : {&row.w_b, &row.w_r, &row.solve_us, &row.tracking_residual_m, &row.constraint_residual,
                    &row.min_joint_margin_rad, &row.angle_error_rad, &row.rcm_error_m})
    *x = row.t_s;
  for (Eigen::Vector3d* v :
       {&row.pd_m, &row.pe_m, &row.pm_m, &row.e_m, &row.d_m, &row.rpy_d_rad, &row.rpy_e_rad, &row.e_rpy_rad})
    v->setConstant(row.t_s);
  for (Eigen::VectorXd* v : {&row.vc, &row.vc_end, &row.vc_plant, &row.vd, &row.drift, &row.theta_rad,
                             &row.theta_meas_rad, &row.u_radps, &row.distance_m})
    v->setConstant(row.t_s);
  row.iterations = -2147483647 - 1;
  row.status = control::StepStatus::MaxIterations;
  std::string line;
  io::append_log_csv_row(line, header, row);
  EXPECT_LE(static_cast<std::int64_t>(line.size()), bound);
  EXPECT_GE(static_cast<std::int64_t>(line.size()), bound - 16);  // a bound, not a guess: within two short cells
}

}  // namespace
}  // namespace holotrack
