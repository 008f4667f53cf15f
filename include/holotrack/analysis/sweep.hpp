#pragma once
// Weight sweeps of the thesis (4.4-4.6): one closed-loop run per weight, in parallel, and the Pareto set of
// the feasible runs in (W_b, W_r).
//   SQP: alpha of eq 3.83 over a grid (the thesis: 0, 0.01, ..., 1, 101 runs);
//   KC:  k_b x k_r of eqs 3.15-3.16 (the thesis: 38 pairs, k_b 0..1000, k_r 0..20);
//   QP:  alpha_b x alpha_r of eq 3.27.
// Which runs are feasible: analysis/feasibility.hpp.
#include <atomic>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "holotrack/analysis/feasibility.hpp"
#include "holotrack/analysis/metrics.hpp"
#include "holotrack/analysis/pareto.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::analysis {

// A grid of values: "a:step:b" (a, a + step, ..., b; step > 0, b reached when (b - a)/step is an integer to
// 1e-9, values computed as a + (b - a) i / N, not accumulated) or a list "v1,v2,...", or one value.
// Throws holotrack::Error({"", 0, option}, "expected ..., got ...").
std::vector<double> parse_grid(const std::string& text, const std::string& option);

// Copies of a method block, one per weight (label kept: it names the block).
std::vector<control::MethodSpec> alpha_grid(const control::MethodSpec& sqp_block, std::span<const double> alpha);
std::vector<control::MethodSpec> gain_grid(const control::MethodSpec& kc_block, std::span<const double> k_b,
                                           std::span<const double> k_r);
std::vector<control::MethodSpec> qp_weight_grid(const control::MethodSpec& qp_block, std::span<const double> alpha_b,
                                                std::span<const double> alpha_r);

struct SweepResult {
  control::MethodSpec method;
  Metrics metrics;
  Rejection rejection = Rejection::None;  // why not feasible, under the sweep's rule
  bool feasible() const { return rejection == Rejection::None; }
};

// (jobs done, jobs total), called from the worker that finished a job; calls may be concurrent.
using SweepProgress = std::function<void(int, int)>;

// (job index, its result), called from the worker that finished the job, before progress; calls may be concurrent.
using SweepDone = std::function<void(std::size_t, const SweepResult&)>;

// (job index, its result, its log), called from the worker that finished the job, before done; calls may be
// concurrent. For keeping the logs (`holotrack sweep --keep-logs`).
using SweepLogDone = std::function<void(std::size_t, const SweepResult&, const sim::Log&)>;

// Runs every job (sim::run of the scenario with that method) on `threads` worker threads (std::thread, an
// atomic job index); each job builds its own controller and plant. Results are in job order and do not depend
// on `threads` (only solve times do). The first exception of a job (in job order) is rethrown after all workers
// stop. When `stop` becomes true, no further job starts (the ones running finish): the jobs that never ran keep
// a default SweepResult, and only the jobs reported to `done` have results. `log_done` sees each job's log.
std::vector<SweepResult> run_sweep(const io::Scenario& scenario, std::span<const control::MethodSpec> jobs, int threads,
                                   const FeasibilityRule& rule, const sim::ControllerFactory& factory,
                                   const SweepProgress& progress = {}, const std::atomic<bool>* stop = nullptr,
                                   const SweepDone& done = {}, const SweepLogDone& log_done = {});

// For each block label, the indices (into results) of its feasible non-dominated runs in (W_b, W_r); and over
// all labels together. Ascending.
std::vector<std::size_t> pareto_by_label(std::span<const SweepResult> results);
std::vector<std::size_t> pareto_overall(std::span<const SweepResult> results);

}  // namespace holotrack::analysis
