// `holotrack run SCENARIO.yaml [--method M]... [--plant ideal|kinematic|mujoco] [--alpha A] [--epsilon E] [--tolerance
// TOL]
//  [--set key=value]... [--out DIR]`: closed-loop runs of a scenario's methods; writes DIR/<label>/log.csv,
// DIR/<label>/frames.json and DIR/summary.json (docs/outputs.md), prints one line per method, then draws
// DIR/report.html (report_command.hpp).
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_error.hpp"
#include "commands.hpp"
#include "disk_space.hpp"
#include "frames_file.hpp"
#include "report_command.hpp"
#include "interrupt.hpp"
#include "holotrack/analysis/metrics.hpp"
#include "holotrack/analysis/running_metrics.hpp"
#include "holotrack/analysis/sweep.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/io/csv_log_stream.hpp"
#include "holotrack/io/summary.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::cli {
namespace {

struct RunOptions {
  std::string scenario;
  std::vector<std::string> methods;
  std::string plant;
  std::optional<double> alpha, epsilon, tolerance;
  std::vector<std::string> sets;
  std::string out;
  bool no_report = false;
};

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// The shortest text that reads back to v (0.05, not 0.050000000000000003), for messages.
std::string short_text(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// Progress on stderr, only on a terminal and only once a run has lasted a second; at most 10 updates a second.
class TerminalProgress {
 public:
  explicit TerminalProgress(std::string label) : label_(std::move(label)), tty_(::isatty(2) == 1) {}
  ~TerminalProgress() {
    if (shown_) std::cerr << "\r\033[K" << std::flush;
  }
  void operator()(int done, int total) {
    if (!tty_ || (done % 16 != 0 && done != total)) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0 || (shown_ && std::chrono::duration<double>(now - last_).count() < 0.1)) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\r%s: %3d%% (%d/%d rows, %.1f s)", label_.c_str(), 100 * done / std::max(total, 1), done,
                 total, elapsed);
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool tty_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

void check_directory_name(const io::Scenario& s, const std::string& label) {
  if (label.empty() || label == "." || label == ".." || label.find_first_of("/\\") != std::string::npos)
    throw Error({s.source, 0, "methods." + label},
                "expected a method name usable as a directory name (no '/', not '.' or '..'), got '" + label + "'");
}

std::string statuses(const analysis::Metrics& m) {
  std::string out;
  for (int s = 0; s < control::step_status_count; ++s) {
    const int count = m.status_counts[static_cast<std::size_t>(s)];
    if (count == 0) continue;
    out += (out.empty() ? "" : ", ") + std::string(control::to_string(static_cast<control::StepStatus>(s))) + " " +
           std::to_string(count);
  }
  return out;
}

void print_table(const io::Scenario& s, const std::vector<io::SummaryEntry>& entries, const std::string& dir) {
  std::size_t width = 6;
  for (const auto& e : entries) width = std::max(width, e.method.label.size());
  std::printf("scenario %s: %s plant, %g s\n", s.name.c_str(), io::to_string(s.plant.kind), s.duration_s);
  std::printf("%-*s  %7s  %9s  %11s  %9s  %9s  %9s  %10s  %9s  %11s  %10s  %9s  %9s  %s\n", static_cast<int>(width),
              "method", "T_s", "max|e|_mm", "max|e+d|_mm", "ISE_x", "ISE_y", "ISE_z", "W_b", "W_r", "max|vc-vd|",
              "max|u|/lim", "rms_du", "solve_us", "statuses");
  for (const auto& e : entries) {
    const analysis::Metrics& m = e.metrics;
    const double vc =
        s.problem.constraints.empty() ? 0.0 : analysis::enforced_constraint_error(m, e.method.kind).max_abs;
    std::printf("%-*s  %7.4g  %9.3f  %11.3f  %9.3g  %9.3g  %9.3g  %10.4g  %9.4g  %11.3g  %10.3f  %9.2g  %9.1f  %s\n",
                static_cast<int>(width), e.method.label.c_str(), e.period_s, 1e3 * m.max_abs_error_m,
                1e3 * m.max_abs_error_without_offset_m, m.ise[0], m.ise[1], m.ise[2], m.W_b, m.W_r, vc,
                m.max_velocity_ratio, m.rms_command_change_radps, m.solve_us.median_us, statuses(m).c_str());
  }
  std::printf(
      "(ISE in m^2 s; max|e+d| is the error without the arm's accuracy offset d; max|vc-vd| in m/s at the level each"
      " method enforces: kc and qp at u, sqp at theta + u T; max|u|/lim the largest command over its velocity limit;"
      " rms_du = sqrt(mean |u(k) - u(k-1)|^2) in rad/s; solve_us is the median)\n");
  std::printf("wrote %s/summary.json and <method>/log.csv\n", dir.c_str());
}

// Before anything runs or is written: every selected method's row count fits an int, and their log.csv files
// (at the longest a row can print, plus the solve times kept beside it) fit the free space of the output disk.
void check_log_fits(const io::Scenario& s, const std::vector<std::size_t>& selected, const std::string& dir) {
  std::int64_t needed = 0;
  for (const std::size_t i : selected) {
    const control::MethodSpec& method = s.methods[i];
    const std::int64_t rows = sim::row_count_wide(s.duration_s, s.problem_for(method).period_s);
    needed += log_csv_bytes_at_most(s, method) + rows * static_cast<std::int64_t>(sizeof(double));
  }
  const std::int64_t available = free_bytes(dir);
  if (needed > available)
    throw Error({s.source, 0, "task.duration_s"}, "expected a run whose logs fit the free space of " + dir +
                                                      ": duration_s = " + short_text(s.duration_s) + " s needs up to " +
                                                      std::to_string(needed) + " bytes of log.csv and solve times (" +
                                                      std::to_string(selected.size()) + " method(s)), the disk has " +
                                                      std::to_string(available) + " bytes free");
}

void run_command(const RunOptions& o) {
  std::vector<std::pair<std::string, std::string>> overrides;
  for (const auto& text : o.sets) overrides.push_back(io::parse_override(text));
  if (!o.plant.empty()) overrides.emplace_back("plant.type", o.plant);
  io::Scenario s = io::load_scenario(o.scenario, overrides);
  const std::vector<std::size_t> selected = sim::select_methods(s, o.methods);
  if (selected.empty()) throw Error({s.source, 0, "methods"}, "expected at least one method block, got none");

  // --alpha, --epsilon, --tolerance set the selected SQP blocks, through the loader (validated like the file).
  std::vector<std::pair<std::string, std::string>> flags;
  auto set_sqp = [&](const std::optional<double>& value, const char* key, const char* flag) {
    if (!value) return;
    bool any = false;
    for (const std::size_t i : selected)
      if (s.methods[i].kind == control::MethodKind::Sqp) {
        flags.emplace_back("methods." + std::to_string(i) + "." + key, number_text(*value));
        any = true;
      }
    if (!any) throw Error({"", 0, flag}, "expected a selected sqp method to apply it to, got none");
  };
  set_sqp(o.alpha, "alpha", "--alpha");
  set_sqp(o.epsilon, "epsilon_radps", "--epsilon");
  set_sqp(o.tolerance, "tolerance", "--tolerance");
  if (!flags.empty()) {
    overrides.insert(overrides.end(), flags.begin(), flags.end());
    s = io::load_scenario(o.scenario, overrides);
  }
  for (const auto& w : s.warnings) warn(s.source + ": " + w);

  const std::string dir = o.out.empty() ? (std::filesystem::path("out") / s.name).string() : o.out;
  check_log_fits(s, selected, dir);
  const sim::ControllerFactory factory = sim::default_controller_factory();
  std::vector<io::SummaryEntry> entries;
  for (const std::size_t i : selected) {
    const control::MethodSpec& method = s.methods[i];
    check_directory_name(s, method.label);
    // log.csv streamed as the rows are made; the metrics as running sums beside it (docs/outputs.md).
    const std::filesystem::path method_dir = std::filesystem::path(dir) / method.label;
    const std::string log_file = method.label + "/log.csv";
    io::CsvLogStream csv((method_dir / "log.csv").string());
    std::error_code ec;
    std::filesystem::create_directories(method_dir, ec);
    if (ec) throw Error({method_dir.string(), 0, ""}, "cannot create the directory: " + ec.message());
    io::FileSamples solve_times((method_dir / "solve_us.tmp").string());
    analysis::MetricsSink metrics(&solve_times);
    sim::LogSinks sinks({&csv, &metrics});
    const int rows = [&] {
      TerminalProgress progress(method.label);
      return sim::run(
          s, method, factory, sinks, [&](int done, int total) { progress(done, total); }, interrupt_flag());
    }();
    const sim::LogHeader& header = metrics.header();
    write_frames_json(s, method.label, (method_dir / "log.csv").string(), (method_dir / "frames.json").string());
    const bool partial = rows < header.rows;
    entries.push_back({method, header.period_s, header.controller, log_file, metrics.metrics(), partial});
    if (interrupted()) break;
  }
  io::write_summary((std::filesystem::path(dir) / "summary.json").string(), s, entries, interrupted());
  print_table(s, entries, dir);
  exit_if_interrupted();
  if (!o.no_report) report_after_command(dir);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run =
      app.add_subcommand("run", "Closed-loop runs of a scenario's methods: log.csv per method and summary.json");
  run->add_option("scenario", o->scenario, "scenario file (docs/scenario.md)")->required()->type_name("SCENARIO.yaml");
  run->add_option("--method", o->methods, "run only these method blocks: a type (kc, qp, sqp) or a name; repeatable")
      ->type_name("M");
  run->add_option("--plant", o->plant, "the simulated robot, overriding plant.type")
      ->check(CLI::IsMember({"ideal", "kinematic", "mujoco"}));
  run->add_option("--alpha", o->alpha, "eq 3.83 weight alpha for the selected sqp methods")->type_name("A");
  run->add_option("--epsilon", o->epsilon, "trust box epsilon (rad/s) for the selected sqp methods")->type_name("E");
  run->add_option("--tolerance", o->tolerance, "KKT / equality tolerance for the selected sqp methods")
      ->type_name("TOL");
  run->add_option("--set", o->sets, "override a scenario key before loading, e.g. --set task.duration_s=10")
      ->type_name("KEY=VALUE");
  run->add_option("--out", o->out, "output directory (default out/<scenario name>)")->type_name("DIR");
  run->add_flag("--no-report", o->no_report, "do not draw DIR/figures/ and DIR/report.html (holotrack report DIR)");
  run->callback([o] { run_command(*o); });
}

}  // namespace holotrack::cli
