// Robustness-study throughput (docs/performance.md, "Robustness studies"): runs per second of the thesis 4.5 study
// (examples/thesis/scleronomic_experiment.yaml, 40 s, 801 steps; the kinematic plant with its latency in [0, 20] ms
// and its accuracy offset in [2.5, 7.5] mm drawn per seed) on 1 and 2 local workers (threads running
// analysis::run_study_run on distinct runs, as `holotrack study --jobs N` does), for
//   kc:     kc_kb500_kr5 (KC, eqs 3.15-3.16);
//   sqp_n1: sqp_recommended with horizon 1 (one-step SQP, eq 3.83-3.85 with its motion cost);
//   sqp_n10: sqp_recommended with horizon 10.
// Each iteration runs the same 4 runs (1 worker: all 4; 2 workers: 2 each); items/s is runs per second. Run with
//   --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true
// so that the 1- and 2-worker figures are measured interleaved (the machine's speed drifts).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "holotrack/analysis/study.hpp"
#include "holotrack/io/study_file.hpp"

namespace {

using namespace holotrack;

constexpr int kRuns = 4;

const analysis::Study& study(const std::string& method) {
  static std::map<std::string, analysis::Study> cache;
  auto it = cache.find(method);
  if (it != cache.end()) return it->second;
  const std::string block = method == "kc" ? "kc_kb500_kr5" : "sqp_recommended";
  const std::string horizon = method == "sqp_n10" ? "10" : "1";
  const std::string path = "/tmp/holotrack_study_bench_" + method + ".yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f,
                 "scenario: %s/examples/thesis/scleronomic_experiment.yaml\nmethod: %s\nset: [%s]\nseeds: %d\n"
                 "plant:\n  latency_s: {uniform: [0, 0.02]}\n  position_disturbance_m: {uniform: [0.0025, 0.0075]}\n",
                 HOLOTRACK_SOURCE_DIR, block.c_str(),
                 method == "kc" ? "task.duration_s=40" : ("methods.sqp_recommended.horizon=" + horizon).c_str(), kRuns);
    std::fclose(f);
  }
  return cache.emplace(method, io::load_study(path)).first->second;
}

void BM_StudyRuns(benchmark::State& state, const std::string& method) {
  const int workers = static_cast<int>(state.range(0));
  const analysis::Study* s = nullptr;
  try {
    s = &study(method);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) {
    std::atomic<int> next{0};
    auto work = [&] {
      for (int r; (r = next.fetch_add(1)) < kRuns;)
        benchmark::DoNotOptimize(analysis::run_study_run(*s, static_cast<std::size_t>(r)).metrics.W_r);
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  state.SetItemsProcessed(state.iterations() * kRuns);
  state.counters["workers"] = workers;
}

BENCHMARK_CAPTURE(BM_StudyRuns, kc, std::string("kc"))->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StudyRuns, sqp_n1, std::string("sqp_n1"))
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StudyRuns, sqp_n10, std::string("sqp_n10"))
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
