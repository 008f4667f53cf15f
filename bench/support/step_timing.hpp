#pragma once
// Per-call timing inside a Google Benchmark loop: every call is timed with steady_clock and the
// distribution is reported as counters (median_us, p99_us, max_us), since the suite's own
// aggregates give means over repetitions, not the tail of single control steps.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace holotrack::bench {

class StepTimer {
 public:
  explicit StepTimer(std::size_t expected = 1 << 16) { samples_us_.reserve(expected); }

  template <typename F>
  void time(F&& call) {
    const auto start = std::chrono::steady_clock::now();
    call();
    const auto stop = std::chrono::steady_clock::now();
    samples_us_.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
  }

  void report(benchmark::State& state) {
    if (samples_us_.empty()) return;
    std::sort(samples_us_.begin(), samples_us_.end());
    auto at = [&](double q) { return samples_us_[static_cast<std::size_t>(q * double(samples_us_.size() - 1))]; };
    state.counters["median_us"] = at(0.5);
    state.counters["p99_us"] = at(0.99);
    state.counters["max_us"] = samples_us_.back();
  }

 private:
  std::vector<double> samples_us_;
};

// The 99th percentile of a benchmark's repetitions (for ComputeStatistics("p99", p99)): the smallest value with at
// least 99 % of the repetitions at or below it.
inline double p99(const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  const auto k = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(s.size()))) - 1;
  return s[std::min(k, s.size() - 1)];
}

}  // namespace holotrack::bench
