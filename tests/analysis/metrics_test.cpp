// The performance indexes of thesis 4.2-4.6 against closed forms (with the trapezoidal rule's error bound), and
// against an independent integration of the log read back from log.csv.
#include "holotrack/analysis/metrics.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

// A log of `rows` samples t_k = k h with e = (a sin(w t), b sin(w t), c), n = 2 joints, one constraint row.
sim::Log synthetic_log(int rows, double h, double a, double b, double c, double w) {
  sim::Log log(rows, 2, 1);
  log.velocity_max = Eigen::Vector2d(2.0, 4.0);
  log.period_s = h;
  log.joint_names = {"j1", "j2"};
  for (int k = 0; k < rows; ++k) {
    const double t = k * h;
    log.t_s[k] = t;
    log.e_m.col(k) = Eigen::Vector3d(a * std::sin(w * t), b * std::sin(w * t), c);
    log.pd_m.col(k) = Eigen::Vector3d(1.0, -0.1, 0.3) + 0.01 * Eigen::Vector3d(std::sin(t), std::cos(t), t / 40);
    log.pe_m.col(k) = log.pd_m.col(k) - log.e_m.col(k);
    log.pm_m.col(k) = log.pe_m.col(k);
    log.w_b[k] = 1.0 + t * t;
    log.w_r[k] = 3.0 - t / 40.0;
    log.vd(0, k) = 0.01 * std::sin(t);
    log.vc(0, k) = log.vd(0, k) + 1e-3 * std::sin(3.0 * k);
    log.vc_end(0, k) = log.vd(0, k) + 2e-3 * std::cos(0.7 * k);
    log.vc_plant(0, k) = log.vd(0, k) - 5e-4;
    log.theta_rad.col(k) = Eigen::Vector2d(0.1 * t, -0.2);
    log.theta_meas_rad.col(k) = log.theta_rad.col(k);
    log.u_radps.col(k) = Eigen::Vector2d(1.5 * std::sin(0.1 * k), 3.0 * std::cos(0.05 * k));
    log.status[static_cast<std::size_t>(k)] = static_cast<control::StepStatus>(k % 7 == 0 ? 2 : (k % 11 == 0 ? 1 : 0));
    log.iterations[k] = k % 5;
    log.solve_us[k] = 10.0 + (k * 37) % 101;
    log.guard_clipped[static_cast<std::size_t>(k)] = k % 13 == 0;
    log.min_joint_margin_rad[k] = 0.5 - 0.001 * k + 0.2 * std::sin(0.01 * k);
  }
  return log;
}

TEST(Metrics, ErrorIntegralsMatchClosedFormsWithinTheTrapezoidBound) {
  // w = pi/2 puts the zeros of sin at the even seconds, on the grid, so |e| is smooth on every interval.
  const double h = 0.01, w = pi / 2, a = 0.004, b = -0.009, c = 0.002;
  const int N = 4000;  // t_f = 40 s, 20 half periods
  const double tf = N * h;
  const sim::Log log = synthetic_log(N + 1, h, a, b, c, w);
  const analysis::Metrics m = analysis::compute_metrics(log);
  const int half_periods = 20;
  // |error of the trapezoidal rule| <= t_f h^2 max|f''| / 12.
  auto bound = [&](double max_f2) { return tf * h * h * max_f2 / 12.0 + 1e-15; };
  for (int axis = 0; axis < 2; ++axis) {
    const double A = axis == 0 ? a : b, A2 = A * A, absA = std::abs(A);
    const double ise = A2 * (tf / 2 - std::sin(2 * w * tf) / (4 * w));      // eq 4.2
    const double iae = absA * 2 * half_periods / w;                         // eq 4.3
    const double itae = absA * pi * half_periods * half_periods / (w * w);  // eq 4.4
    auto F = [&](double t) {
      return t * t / 4 - t * std::sin(2 * w * t) / (4 * w) - std::cos(2 * w * t) / (8 * w * w);
    };
    const double itse = A2 * (F(tf) - F(0.0));  // eq 4.5 with t
    EXPECT_NEAR(m.ise[axis], ise, bound(2 * A2 * w * w));
    EXPECT_NEAR(m.iae[axis], iae, bound(absA * w * w));
    EXPECT_NEAR(m.itae[axis], itae, bound(absA * (2 * w + tf * w * w)));
    EXPECT_NEAR(m.itse[axis], itse, bound(A2 * (2 * w + 2 * tf * w * w)));
    // The closed forms are not trivially met: the bound is far below the values.
    EXPECT_LT(bound(absA * (2 * w + tf * w * w)), 1e-3 * itae);
  }
  // A constant error: every integrand is at most linear in t, so the rule is exact (rounding only).
  EXPECT_NEAR(m.ise[2], c * c * tf, 1e-15);
  EXPECT_NEAR(m.iae[2], c * tf, 1e-13);
  EXPECT_NEAR(m.itae[2], c * tf * tf / 2, 1e-12);
  EXPECT_NEAR(m.itse[2], c * c * tf * tf / 2, 1e-14);
  EXPECT_NEAR(m.l2[2], c * std::sqrt(N + 1.0), 1e-15);
  // l2 of eq 4.6 over the samples and ISE of the trapezoidal rule: l2^2 h = ISE + h (e_0^2 + e_N^2) / 2 exactly, the
  // relation that Table 4.4 shows (KC: ISE e_x 6.33e-6 / T = 0.05 s -> l2 = 1.13e-2).
  for (int axis = 0; axis < 3; ++axis) {
    const double e0 = log.e_m(axis, 0), eN = log.e_m(axis, N);
    EXPECT_NEAR(m.l2[axis] * m.l2[axis] * h, m.ise[axis] + h * (e0 * e0 + eN * eN) / 2, 1e-12 * m.ise[axis]);
  }
  EXPECT_NEAR(m.max_abs_error_axis_m[0], std::abs(a), 1e-12);  // sin reaches 1 at t = 1, 5, ... (on the grid)
  EXPECT_NEAR(m.max_abs_error_m, std::abs(b), 1e-12);
  EXPECT_EQ(m.max_abs_error_without_offset_m, m.max_abs_error_m);  // no offset in this log
  // With an accuracy offset d = -e on x, the error without it is that of the other axes.
  sim::Log shifted = log;
  shifted.d_m.row(0) = -shifted.e_m.row(0);
  EXPECT_NEAR(analysis::compute_metrics(shifted).max_abs_error_without_offset_m, std::max(std::abs(b), c), 1e-15);
  EXPECT_EQ(m.rows, N + 1);
  EXPECT_NEAR(m.duration_s, tf, 1e-12);
}

TEST(Metrics, ManipulabilityIntegralsAreExactForPolynomials) {
  const double h = 0.05;
  const int N = 800;
  const double tf = N * h;
  const sim::Log log = synthetic_log(N + 1, h, 0.0, 0.0, 0.0, 1.0);
  const analysis::Metrics m = analysis::compute_metrics(log);
  // w_b = 1 + t^2: the rule's error is exactly t_f h^2 f'' / 12 = t_f h^2 / 6 (eq 4.13).
  EXPECT_NEAR(m.W_b, tf + tf * tf * tf / 3 + tf * h * h / 6, 1e-12 * m.W_b);
  // w_r linear: exact (eq 4.14).
  EXPECT_NEAR(m.W_r, 3 * tf - tf / 2, 1e-12 * m.W_r);
  // A non-uniform grid integrates a linear function exactly too.
  Eigen::VectorXd t(5), f(5);
  t << 0.0, 0.1, 0.35, 0.4, 1.0;
  f = 2.0 * t.array() + 1.0;
  EXPECT_NEAR(analysis::trapezoid(t, f), 2.0, 1e-15);
  EXPECT_EQ(analysis::trapezoid(t.head(1), f.head(1)), 0.0);
}

TEST(Metrics, CountsExtremesAndSolveTimes) {
  const int rows = 1000;
  const sim::Log log = synthetic_log(rows, 0.05, 0.001, 0.001, 0.0, 1.0);
  const analysis::Metrics m = analysis::compute_metrics(log);
  // Independent tallies of the same columns.
  std::array<int, control::step_status_count> counts{};
  int clipped = 0;
  double max_vc = 0, sum_vc = 0, max_end = 0, sum_end = 0, ratio = 0, margin = INFINITY, max_u = 0, change_sq = 0;
  for (int k = 0; k < rows; ++k) {
    ++counts[k % 7 == 0 ? 2 : (k % 11 == 0 ? 1 : 0)];
    clipped += k % 13 == 0;
    const double d = 1e-3 * std::sin(3.0 * k), d_end = 2e-3 * std::cos(0.7 * k);
    max_vc = std::max(max_vc, std::abs(d));
    sum_vc += d * d;
    max_end = std::max(max_end, std::abs(d_end));
    sum_end += d_end * d_end;
    ratio = std::max({ratio, std::abs(1.5 * std::sin(0.1 * k)) / 2.0, std::abs(3.0 * std::cos(0.05 * k)) / 4.0});
    max_u = std::max({max_u, std::abs(1.5 * std::sin(0.1 * k)), std::abs(3.0 * std::cos(0.05 * k))});
    if (k > 0) {  // the command's change, from the same formulas
      const double d1 = 1.5 * (std::sin(0.1 * k) - std::sin(0.1 * (k - 1))),
                   d2 = 3.0 * (std::cos(0.05 * k) - std::cos(0.05 * (k - 1)));
      change_sq += d1 * d1 + d2 * d2;
    }
    margin = std::min(margin, 0.5 - 0.001 * k + 0.2 * std::sin(0.01 * k));
  }
  EXPECT_EQ(m.status_counts, counts);
  EXPECT_EQ(m.count(control::StepStatus::Infeasible), counts[2]);
  EXPECT_EQ(m.guard_clipped_steps, clipped);
  EXPECT_EQ(m.iterations_max, 4);
  // The synthetic vc - vd is recomputed here from its formula: agreement to rounding of |v| ~ 0.01.
  EXPECT_NEAR(m.vc.max_abs, max_vc, 1e-17);
  EXPECT_NEAR(m.vc.rms, std::sqrt(sum_vc / rows), 1e-15);
  EXPECT_NEAR(m.vc_end.max_abs, max_end, 1e-17);
  EXPECT_NEAR(m.vc_end.rms, std::sqrt(sum_end / rows), 1e-15);
  EXPECT_NEAR(m.vc_plant.max_abs, 5e-4, 1e-17);
  EXPECT_NEAR(m.vc_plant.rms, 5e-4, 1e-17);
  EXPECT_NEAR(m.max_velocity_ratio, ratio, 1e-15);
  EXPECT_NEAR(m.max_abs_command_radps, max_u, 1e-15);
  // sqrt(mean of 999 squared changes of size ~0.15): rounding of the differences, ~1e-16 each, well below 1e-13.
  EXPECT_NEAR(m.rms_command_change_radps, std::sqrt(change_sq / (rows - 1)), 1e-13);
  EXPECT_EQ(m.min_joint_margin_rad, margin);

  // Order statistics: a shuffled 1..1000 (even count) and 1..1001 (odd).
  std::mt19937 rng(4);
  for (const int n : {1000, 1001}) {
    Eigen::VectorXd times(n);
    for (int i = 0; i < n; ++i) times[i] = i + 1.0;
    std::shuffle(times.data(), times.data() + n, rng);
    const auto s = analysis::solve_time_stats(times);
    EXPECT_EQ(s.median_us, n == 1000 ? 500.5 : 501.0);
    EXPECT_EQ(s.p99_us, std::ceil(0.99 * n));  // nearest rank: 990 and 991
    EXPECT_EQ(s.max_us, n);
  }
  const auto one = analysis::solve_time_stats(Eigen::VectorXd::Constant(1, 7.0));
  EXPECT_EQ(one.median_us, 7.0);
  EXPECT_EQ(one.p99_us, 7.0);
}

// ---- log.csv read back by a parser of its own ------------------------------------------------------------------

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
  std::vector<double> numbers(const std::string& name) const {
    const int c = column(name);
    std::vector<double> out;
    for (const auto& r : rows) out.push_back(std::strtod(r[static_cast<std::size_t>(c)].c_str(), nullptr));
    return out;
  }
};

Table read_csv(const std::string& path) {
  std::ifstream in(path);
  Table t;
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  std::getline(in, line);
  t.header = split(line);
  while (std::getline(in, line))
    if (!line.empty()) t.rows.push_back(split(line));
  return t;
}

double integrate(const std::vector<double>& t, const std::vector<double>& f) {
  double s = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) s += (t[k] - t[k - 1]) * (f[k] + f[k - 1]) / 2;
  return s;
}

TEST(LogCsv, ReadsBackExactlyAndReproducesTheMetrics) {
  const sim::Log log = synthetic_log(801, 0.05, 0.004, -0.002, 0.001, 0.3);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("holotrack_metrics_test_" + std::to_string(::getpid()));
  const std::string path = (dir / "run" / "log.csv").string();
  io::write_log_csv(log, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const Table t = read_csv(path);
  for (const char* name : {"t",       "pd_x", "pd_y", "pd_z",   "pe_x",       "pe_y",     "pe_z",         "e_x",
                           "e_y",     "e_z",  "vc_1", "vd_1",   "vc_end_1",   "w_b",      "w_r",          "theta_1",
                           "theta_2", "u_1",  "u_2",  "status", "iterations", "solve_us", "guard_clipped"})
    EXPECT_GE(t.column(name), 0) << name;
  EXPECT_LT(t.column("t"), t.column("e_x"));
  EXPECT_LT(t.column("theta_2"), t.column("u_1"));
  ASSERT_EQ(t.rows.size(), 801u);
  for (const auto& r : t.rows) ASSERT_EQ(r.size(), t.header.size());
  // %.17g reads back to the same double.
  const auto tt = t.numbers("t"), ex = t.numbers("e_x"), ey = t.numbers("e_y"), ez = t.numbers("e_z");
  const auto wb = t.numbers("w_b"), wr = t.numbers("w_r"), vc = t.numbers("vc_1"), vd = t.numbers("vd_1");
  for (int k = 0; k < 801; ++k) {
    ASSERT_EQ(tt[static_cast<std::size_t>(k)], log.t_s[k]);
    ASSERT_EQ(ex[static_cast<std::size_t>(k)], log.e_m(0, k));
    ASSERT_EQ(vc[static_cast<std::size_t>(k)], log.vc(0, k));
  }
  EXPECT_EQ(t.rows[0][static_cast<std::size_t>(t.column("status"))], "infeasible");  // k = 0: k % 7 == 0
  EXPECT_EQ(t.rows[1][static_cast<std::size_t>(t.column("status"))], "solved");
  EXPECT_EQ(t.rows[11][static_cast<std::size_t>(t.column("status"))], "inaccurate");

  const analysis::Metrics m = analysis::compute_metrics(log);
  auto rel = [](double x) { return 1e-12 * std::abs(x) + 1e-18; };  // summation order differs: rounding only
  const std::vector<const std::vector<double>*> axes{&ex, &ey, &ez};
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> sq, ab, tab, tsq;
    double sum_sq = 0.0;
    for (std::size_t k = 0; k < tt.size(); ++k) {
      const double e = (*axes[static_cast<std::size_t>(axis)])[k];
      sq.push_back(e * e);
      ab.push_back(std::abs(e));
      tab.push_back(tt[k] * std::abs(e));
      tsq.push_back(tt[k] * e * e);
      sum_sq += e * e;
    }
    EXPECT_NEAR(m.ise[axis], integrate(tt, sq), rel(m.ise[axis]));
    EXPECT_NEAR(m.iae[axis], integrate(tt, ab), rel(m.iae[axis]));
    EXPECT_NEAR(m.itae[axis], integrate(tt, tab), rel(m.itae[axis]));
    EXPECT_NEAR(m.itse[axis], integrate(tt, tsq), rel(m.itse[axis]));
    EXPECT_NEAR(m.l2[axis], std::sqrt(sum_sq), rel(m.l2[axis]));
  }
  EXPECT_NEAR(m.W_b, integrate(tt, wb), rel(m.W_b));
  EXPECT_NEAR(m.W_r, integrate(tt, wr), rel(m.W_r));
  double max_vc = 0.0;
  for (std::size_t k = 0; k < vc.size(); ++k) max_vc = std::max(max_vc, std::abs(vc[k] - vd[k]));
  EXPECT_EQ(m.vc.max_abs, max_vc);
  std::filesystem::remove_all(dir);
}

TEST(LogCsv, UnwritablePathThrowsAUserError) {
  const sim::Log log = synthetic_log(3, 0.05, 0.0, 0.0, 0.0, 1.0);
  // A regular file where a directory should be.
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("holotrack_metrics_file_" + std::to_string(::getpid()));
  { std::ofstream(file) << "x"; }
  EXPECT_THROW(io::write_log_csv(log, (file / "log.csv").string()), Error);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace holotrack
