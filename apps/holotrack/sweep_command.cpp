// `holotrack sweep SCENARIO.yaml [--alpha GRID] [--kb GRID] [--kr GRID] [--alpha-b GRID] [--alpha-r GRID]
//  [--method M]... [--jobs N] [--plant ideal|kinematic|mujoco] [--set key=value]... [--feasible strict|thesis]
//  [--feasible-start-s S] [--feasible-end-s S] [--feasible-error-mm E]
//  [--feasible-vc V] [--out DIR] [--resume] [--keep-logs]`: one closed-loop run per weight (thesis 4.4-4.6), in
// parallel; writes DIR/sweep.csv and DIR/pareto.csv (docs/outputs.md), with --keep-logs every run's log under
// DIR/runs/ (kept_logs.hpp), prints the Pareto sets, then draws DIR/report.html.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "cli_error.hpp"
#include "commands.hpp"
#include "report_command.hpp"
#include "interrupt.hpp"
#include "sweep_resume.hpp"
#include "holotrack/analysis/sweep.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::cli {
namespace {

struct SweepOptions {
  std::string scenario;
  std::string alpha, kb, kr, alpha_b, alpha_r;
  std::vector<std::string> methods;
  int jobs = 0;
  std::string plant;
  std::vector<std::string> sets;
  std::string feasible = "strict";  // the feasibility rule (analysis/feasibility.hpp)
  double feasible_error_mm = 5.0;
  double feasible_vc = -1.0;  // < 0: the rule's default (strict: none; thesis: 5 mm/s)
  double feasible_start_s = 5.0, feasible_end_s = 1.0;
  std::string out;
  bool no_report = false;
  bool resume = false;
  bool keep_logs = false;
};

std::vector<double> grid_or(const std::string& text, const char* option, double own) {
  return text.empty() ? std::vector<double>{own} : analysis::parse_grid(text, option);
}

// The runs of one method block: its kind's grid, or the block as it is when no grid applies to its kind.
std::vector<control::MethodSpec> block_jobs(const control::MethodSpec& block, const SweepOptions& o,
                                            const std::string& source) {
  std::vector<control::MethodSpec> jobs;
  switch (block.kind) {
    case control::MethodKind::Sqp:
      jobs = analysis::alpha_grid(block, grid_or(o.alpha, "--alpha", block.sqp.alpha));
      break;
    case control::MethodKind::Kc: {
      const auto kb = grid_or(o.kb, "--kb", block.kc.k_b), kr = grid_or(o.kr, "--kr", block.kc.k_r);
      jobs = analysis::gain_grid(block, kb, kr);
      break;
    }
    case control::MethodKind::Qp: {
      const auto ab = grid_or(o.alpha_b, "--alpha-b", block.qp.alpha_b),
                 ar = grid_or(o.alpha_r, "--alpha-r", block.qp.alpha_r);
      jobs = analysis::qp_weight_grid(block, ab, ar);
      break;
    }
  }
  // The weights come from the command line: validate them as the scenario's own values are.
  for (const auto& job : jobs) {
    switch (job.kind) {
      case control::MethodKind::Sqp: job.sqp.validate(source, "methods." + job.label); break;
      case control::MethodKind::Kc:
        job.kc.validate(static_cast<int>(job.kc.kp_per_s.size()), source, "methods." + job.label);
        break;
      case control::MethodKind::Qp: job.qp.validate(source, "methods." + job.label); break;
    }
  }
  return jobs;
}

std::string weights(const control::MethodSpec& m) {
  char buffer[96];
  switch (m.kind) {
    case control::MethodKind::Sqp: std::snprintf(buffer, sizeof buffer, "alpha=%g", m.sqp.alpha); break;
    case control::MethodKind::Kc: std::snprintf(buffer, sizeof buffer, "k_b=%g k_r=%g", m.kc.k_b, m.kc.k_r); break;
    case control::MethodKind::Qp:
      std::snprintf(buffer, sizeof buffer, "alpha_b=%g alpha_r=%g", m.qp.alpha_b, m.qp.alpha_r);
      break;
  }
  return buffer;
}

// The rule of --feasible and its bounds, checked against the scenario (the thesis rule's window must hold rows).
analysis::FeasibilityRule feasibility_rule(const SweepOptions& o, const io::Scenario& s) {
  analysis::FeasibilityRule rule;
  rule.kind = o.feasible == "thesis" ? analysis::FeasibilityKind::Thesis : analysis::FeasibilityKind::Strict;
  rule.max_abs_error_m = 1e-3 * o.feasible_error_mm;
  if (o.feasible_vc >= 0.0)
    rule.max_abs_vc_error = o.feasible_vc;
  else if (rule.kind == analysis::FeasibilityKind::Thesis)
    rule.max_abs_vc_error = 0.005;  // 5 mm/s on the arm: v_c "reaches the objective" (thesis 4.5, Fig 4.23)
  rule.window_start_s = o.feasible_start_s;
  rule.window_end_s = o.feasible_end_s;
  if (rule.kind == analysis::FeasibilityKind::Thesis && !(o.feasible_start_s + o.feasible_end_s < s.duration_s))
    throw Error({"", 0, "--feasible-start-s"}, "expected a window [start, duration - end] that holds part of the " +
                                                   std::to_string(s.duration_s) + " s run, got start " +
                                                   std::to_string(o.feasible_start_s) + " s and end " +
                                                   std::to_string(o.feasible_end_s) + " s");
  return rule;
}

// "strict: no infeasible/fallback step, max|e + d| <= 5 mm" and the like, for the printed summary.
std::string rule_text(const analysis::FeasibilityRule& rule) {
  char buffer[200];
  if (rule.kind == analysis::FeasibilityKind::Thesis)
    std::snprintf(buffer, sizeof buffer,
                  "thesis: from %g s to %g s before the end, max|e + d| <= %g mm, max|vc - vd| <= %g on the arm",
                  rule.window_start_s, rule.window_end_s, 1e3 * rule.max_abs_error_m, rule.max_abs_vc_error);
  else if (std::isfinite(rule.max_abs_vc_error))
    std::snprintf(buffer, sizeof buffer, "strict: no infeasible/fallback step, max|e + d| <= %g mm, max|vc-vd| <= %g",
                  1e3 * rule.max_abs_error_m, rule.max_abs_vc_error);
  else
    std::snprintf(buffer, sizeof buffer, "strict: no infeasible/fallback step, max|e + d| <= %g mm",
                  1e3 * rule.max_abs_error_m);
  return buffer;
}

void sweep_command(const SweepOptions& o) {
  if (o.alpha.empty() && o.kb.empty() && o.kr.empty() && o.alpha_b.empty() && o.alpha_r.empty())
    throw Error({"", 0, "--alpha"},
                "expected a grid to sweep (--alpha for sqp, --kb/--kr for kc, --alpha-b/--alpha-r for qp), got none");
  if (!(o.feasible_error_mm > 0.0))
    throw Error({"", 0, "--feasible-error-mm"}, "expected a bound > 0 mm, got " + std::to_string(o.feasible_error_mm));
  std::vector<std::pair<std::string, std::string>> overrides;
  for (const auto& text : o.sets) overrides.push_back(io::parse_override(text));
  if (!o.plant.empty()) overrides.emplace_back("plant.type", o.plant);
  const io::Scenario s = io::load_scenario(o.scenario, overrides);
  for (const auto& w : s.warnings) warn(s.source + ": " + w);
  const std::vector<std::size_t> selected = sim::select_methods(s, o.methods);
  if (selected.empty()) throw Error({s.source, 0, "methods"}, "expected at least one method block, got none");

  std::vector<control::MethodSpec> jobs;
  for (const std::size_t i : selected) {
    const auto part = block_jobs(s.methods[i], o, s.source);
    jobs.insert(jobs.end(), part.begin(), part.end());
  }
  const analysis::FeasibilityRule rule = feasibility_rule(o, s);
  const int threads = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  const bool tty = ::isatty(2) == 1;
  const auto start = std::chrono::steady_clock::now();
  std::mutex mutex;
  bool shown = false;
  auto progress = [&](int done, int total) {
    if (!tty) return;
    std::lock_guard lock(mutex);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed < 1.0) return;
    shown = true;
    std::fprintf(stderr, "\rsweep: %d/%d runs (%.1f s)", done, total, elapsed);
    std::fflush(stderr);
  };
  const std::filesystem::path dir =
      o.out.empty() ? std::filesystem::path("out") / s.name : std::filesystem::path(o.out);
  const SweepOutcome outcome =
      run_resumable_sweep(s, jobs, threads, rule, progress, {o.scenario, overrides, dir, o.resume, o.keep_logs});
  const auto& results = outcome.results;
  if (shown) std::cerr << "\r\033[K" << std::flush;

  const auto front = analysis::pareto_by_label(results);
  const auto overall = analysis::pareto_overall(results);
  io::write_sweep_csv(results, (dir / "sweep.csv").string());
  io::write_pareto_csv(results, front, overall, (dir / "pareto.csv").string());

  struct Counts {
    int runs = 0, feasible = 0;
    std::map<std::string, int> rejected;  // by the rule's test
  };
  std::map<std::string, Counts> per_label;
  for (const auto& r : results) {
    auto& c = per_label[r.method.label];
    ++c.runs;
    c.feasible += r.feasible() ? 1 : 0;
    if (!r.feasible()) ++c.rejected[analysis::to_string(r.rejection)];
  }
  std::printf("scenario %s: %zu runs on %d threads (feasible, %s)\n", s.name.c_str(), results.size(),
              std::min(threads, std::max(1, static_cast<int>(results.size()))), rule_text(rule).c_str());
  std::printf("(d: the plant's tip accuracy offset, which no method can act on)\n");
  for (const auto& [label, counts] : per_label) {
    int in_front = 0;
    for (const std::size_t i : front) in_front += results[i].method.label == label ? 1 : 0;
    std::string rejected;
    for (const auto& [test, n] : counts.rejected)
      rejected += (rejected.empty() ? " (rejected: " : ", ") + test + " " + std::to_string(n);
    if (!rejected.empty()) rejected += ")";
    std::printf("%s: %d runs, %d feasible%s, %d in the Pareto set\n", label.c_str(), counts.runs, counts.feasible,
                rejected.c_str(), in_front);
    for (const std::size_t i : front) {
      const auto& r = results[i];
      if (r.method.label != label) continue;
      bool global = false;
      for (const std::size_t j : overall) global = global || j == i;
      std::printf("  %-22s W_b %-11.5g W_r %-9.5g max|e + d| %6.3f mm%s\n", weights(r.method).c_str(), r.metrics.W_b,
                  r.metrics.W_r, 1e3 * r.metrics.max_abs_error_without_offset_m,
                  global ? "  (non-dominated overall)" : "");
    }
  }
  std::printf("wrote %s and %s\n", (dir / "sweep.csv").string().c_str(), (dir / "pareto.csv").string().c_str());
  if (o.keep_logs)
    std::printf("kept %zu run logs in %s (index.json)\n", results.size(), (dir / "runs").string().c_str());
  if (outcome.resumed > 0) std::printf("(%zu runs read back from the journal)\n", outcome.resumed);
  if (outcome.partial)
    std::printf("partial: %zu of %zu runs; holotrack sweep --resume with the same arguments continues\n",
                results.size(), outcome.total);
  exit_if_interrupted();
  if (!o.no_report) report_after_command(dir.string());
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sweep =
      app.add_subcommand("sweep", "One closed-loop run per weight, in parallel: sweep.csv and pareto.csv");
  sweep->add_option("scenario", o->scenario, "scenario file (docs/scenario.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  sweep->add_option("--alpha", o->alpha, "eq 3.83 weights of the sqp blocks: a:step:b or v1,v2,... (thesis: 0:0.01:1)")
      ->type_name("GRID");
  sweep->add_option("--kb", o->kb, "eq 3.15 gains k_b of the kc blocks (e.g. 0:5:1000)")->type_name("GRID");
  sweep->add_option("--kr", o->kr, "eq 3.16 gains k_r of the kc blocks (e.g. 0,5,10)")->type_name("GRID");
  sweep->add_option("--alpha-b", o->alpha_b, "eq 3.27 weights alpha_b of the qp blocks")->type_name("GRID");
  sweep->add_option("--alpha-r", o->alpha_r, "eq 3.27 weights alpha_r of the qp blocks")->type_name("GRID");
  sweep
      ->add_option("--method", o->methods, "sweep only these method blocks: a type (kc, qp, sqp) or a name; repeatable")
      ->type_name("M");
  sweep->add_option("--jobs", o->jobs, "worker threads (default: the hardware's); results do not depend on it")
      ->check(CLI::PositiveNumber)
      ->type_name("N");
  sweep->add_option("--plant", o->plant, "the simulated robot, overriding plant.type")
      ->check(CLI::IsMember({"ideal", "kinematic", "mujoco"}));
  sweep->add_option("--set", o->sets, "override a scenario key before loading, e.g. --set task.duration_s=12")
      ->type_name("KEY=VALUE");
  sweep
      ->add_option("--feasible", o->feasible,
                   "which runs count for the Pareto set: strict (no infeasible or fallback step, the bounds over the "
                   "whole run) or thesis (statuses not judged, the bounds from --feasible-start-s after the start to "
                   "--feasible-end-s before the end, the constraint on the arm); default strict")
      ->check(CLI::IsMember({"strict", "thesis"}))
      ->type_name("RULE");
  sweep->add_option("--feasible-start-s", o->feasible_start_s, "thesis rule: the start-up left out (default 5 s)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("S");
  sweep->add_option("--feasible-end-s", o->feasible_end_s, "thesis rule: the trajectory's end left out (default 1 s)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("S");
  sweep
      ->add_option("--feasible-error-mm", o->feasible_error_mm,
                   "a run is feasible when max over time and axes of |e + d| (the error without the plant's accuracy "
                   "offset d) is at most this (default 5 mm)")
      ->type_name("E");
  sweep
      ->add_option("--feasible-vc", o->feasible_vc,
                   "and max |vc - vd| is at most this (m/s, rad/s): strict, at the level the method enforces, no "
                   "bound by default; thesis, on the arm, default 0.005")
      ->check(CLI::NonNegativeNumber)
      ->type_name("V");
  sweep->add_option("--out", o->out, "output directory (default out/<scenario name>)")->type_name("DIR");
  sweep->add_flag("--no-report", o->no_report, "do not draw DIR/figures/ and DIR/report.html (holotrack report DIR)");
  sweep->add_flag("--resume", o->resume,
                  "continue an interrupted sweep from DIR/sweep.journal: finished runs are not recomputed");
  sweep->add_flag("--keep-logs", o->keep_logs,
                  "keep every run's log.csv and summary.json in DIR/runs/<label>/<weights>/ (the page's click loads "
                  "its curves); refused when they would not fit the disk");
  sweep->callback([o] { sweep_command(*o); });
}

}  // namespace holotrack::cli
