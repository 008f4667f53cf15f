// Whole closed loops and weight sweeps on the thesis 4.5 scenario (examples/thesis/scleronomic_experiment.yaml:
// Baxter, eq 4.9 for 40 s, the elbow plane constraint of eq 4.10), on the ideal arm so that the controller's cost
// is what is measured (the file's kinematic arm adds a latency under which SQP's deadbeat step is not stable).
// That file has no QP block (the thesis' QP never met the constraint on the robot): the QP block of the same task
// in simulation (scleronomic_simulation.yaml, thesis 4.4) runs on it instead.
//   BM_ClosedLoop/<method>: 801 steps (t = 0 .. 40 s at T = 0.05 s), log and metrics included.
//   BM_AlphaSweep/threads:N: the 101 weights alpha = 0, 0.01, ..., 1 of the SQP block (thesis 4.5), N workers.
#include <benchmark/benchmark.h>

#include <string>
#include <thread>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/analysis/sweep.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace {

using namespace holotrack;

io::Scenario load(const char* name) {
  return io::load_scenario(std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/" + name, {{"plant.type", "ideal"}});
}

const io::Scenario& scenario() {
  static const io::Scenario s = load("scleronomic_experiment.yaml");
  return s;
}

// The first method block of a kind in the 4.5 file, else in the 4.4 file; nullptr when neither has one.
const control::MethodSpec* first_of(control::MethodKind kind) {
  static const io::Scenario simulation = load("scleronomic_simulation.yaml");
  for (const io::Scenario* s : {&scenario(), &simulation})
    for (const auto& m : s->methods)
      if (m.kind == kind) return &m;
  return nullptr;
}

void BM_ClosedLoop(benchmark::State& state, control::MethodKind kind) {
  const control::MethodSpec* method = first_of(kind);
  if (!method) {
    state.SkipWithError("no such method block in the scenario");
    return;
  }
  const auto factory = sim::default_controller_factory();
  double median_us = 0.0, max_us = 0.0;
  int rows = 0;
  for (auto _ : state) {
    try {
      const sim::Log log = sim::run(scenario(), *method, factory);
      const analysis::Metrics m = analysis::compute_metrics(log);
      benchmark::DoNotOptimize(m.W_r);
      median_us = m.solve_us.median_us;
      max_us = m.solve_us.max_us;
      rows = log.rows();
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  state.counters["steps"] = rows;
  state.counters["us_per_step"] =
      benchmark::Counter(rows, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["step_median_us"] = median_us;
  state.counters["step_max_us"] = max_us;
  state.SetLabel(method->label);
}
BENCHMARK_CAPTURE(BM_ClosedLoop, kc, control::MethodKind::Kc)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClosedLoop, qp, control::MethodKind::Qp)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClosedLoop, sqp, control::MethodKind::Sqp)->Unit(benchmark::kMillisecond);

void BM_AlphaSweep(benchmark::State& state) {
  const control::MethodSpec* sqp = first_of(control::MethodKind::Sqp);
  if (!sqp) {
    state.SkipWithError("no sqp block in the scenario");
    return;
  }
  const auto alpha = analysis::parse_grid("0:0.01:1", "--alpha");
  const auto jobs = analysis::alpha_grid(*sqp, alpha);
  const int threads = static_cast<int>(state.range(0));
  const auto factory = sim::default_controller_factory();
  for (auto _ : state) {
    try {
      const auto results = analysis::run_sweep(scenario(), jobs, threads, {}, factory);
      benchmark::DoNotOptimize(results.data());
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  state.counters["runs"] = static_cast<double>(jobs.size());
  state.counters["hardware_threads"] = std::thread::hardware_concurrency();
}
BENCHMARK(BM_AlphaSweep)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
