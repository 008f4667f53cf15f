// DenseQp per-solve time at the control loop's sizes, cold and warm started.
// Each benchmark cycles through a closed sequence of slowly drifting problems (like successive
// control ticks) and times every solve: counters give the per-solve median, p99 and max in
// microseconds, and the mean iterations and active constraints.
#include "holotrack/solvers/dense_qp.hpp"

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace {

namespace hs = holotrack::solvers;
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  MatrixXd H, Ae, Ai;
  VectorXd g, be, cl, cu, xl, xu;
};

// `ticks` problems whose feasible point and objective drift periodically (so the sequence
// closes on itself); bounds are a box of half-width 0.5 around the point, and the unconstrained
// optimum lies about 1 away, so a good share of the bounds is active.
std::vector<Problem> drifting_sequence(int n, int m_eq, int m_in, int ticks, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  auto gaussian = [&](int rows, int cols) {
    MatrixXd m(rows, cols);
    for (int k = 0; k < m.size(); ++k) m.data()[k] = normal(rng);
    return m;
  };
  const MatrixXd M = gaussian(n, n);
  const MatrixXd H = M * M.transpose() / n + 0.1 * MatrixXd::Identity(n, n);
  const MatrixXd Ae = gaussian(m_eq, n), Ai = gaussian(m_in, n) / std::sqrt(double(n));
  const VectorXd x0 = gaussian(n, 1), pull = gaussian(n, 1), phase = 2.0 * std::numbers::pi * gaussian(n, 1);
  std::vector<Problem> sequence;
  for (int t = 0; t < ticks; ++t) {
    const double angle = 2.0 * std::numbers::pi * t / ticks;
    const VectorXd x = x0 + 0.2 * (phase.array() + angle).sin().matrix();
    const VectorXd target = x + (pull.array() + 0.5 * (phase.array() + 2.0 * angle).cos()).matrix();
    Problem p{H,
              Ae,
              Ai,
              -H * target,
              Ae * x,
              Ai * x - VectorXd::Constant(m_in, 0.3),
              Ai * x + VectorXd::Constant(m_in, 0.3),
              x - VectorXd::Constant(n, 0.5),
              x + VectorXd::Constant(n, 0.5)};
    sequence.push_back(std::move(p));
  }
  return sequence;
}

void solve_sequence(benchmark::State& state, int n, int m_eq, int m_in, bool warm) {
  const std::vector<Problem> sequence = drifting_sequence(n, m_eq, m_in, 200, 1);
  hs::DenseQpSettings settings;
  settings.warm_start = warm;
  hs::DenseQp solver(n, m_eq, m_in, settings);
  VectorXd x(n);
  std::vector<double> micros;
  micros.reserve(std::size_t(state.max_iterations));
  long iterations = 0, active = 0, failures = 0;
  std::size_t tick = 0;
  for (auto _ : state) {
    const Problem& p = sequence[tick++ % sequence.size()];
    const auto start = std::chrono::steady_clock::now();
    const hs::QpInfo info = solver.solve(p.H, p.g, p.Ae, p.be, p.Ai, p.cl, p.cu, p.xl, p.xu, x);
    micros.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    benchmark::DoNotOptimize(x.data());
    iterations += info.iterations;
    active += info.active_count;
    failures += info.status != hs::QpStatus::Solved;
  }
  std::sort(micros.begin(), micros.end());
  const auto at = [&](double q) { return micros[std::size_t(q * double(micros.size() - 1))]; };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = micros.back();
  state.counters["iterations"] = double(iterations) / double(micros.size());
  state.counters["active"] = double(active) / double(micros.size());
  if (failures > 0) state.SkipWithError("a solve did not return Solved");
}

void configure(benchmark::internal::Benchmark* b) {
  b->ArgNames({"warm"})->Arg(0)->Arg(1)->Iterations(20000)->Repetitions(5)->ReportAggregatesOnly(true)->Unit(
      benchmark::kMicrosecond);
}

void BM_DenseQp_n7_eq3_bounds14(benchmark::State& state) { solve_sequence(state, 7, 3, 0, state.range(0) != 0); }
void BM_DenseQp_n20_eq10_bounds40(benchmark::State& state) { solve_sequence(state, 20, 10, 0, state.range(0) != 0); }
void BM_DenseQp_n20_eq10_rows20_bounds40(benchmark::State& state) {
  solve_sequence(state, 20, 10, 20, state.range(0) != 0);
}
void BM_DenseQp_n56_eq3_bounds112(benchmark::State& state) { solve_sequence(state, 56, 3, 0, state.range(0) != 0); }

BENCHMARK(BM_DenseQp_n7_eq3_bounds14)->Apply(configure);
BENCHMARK(BM_DenseQp_n20_eq10_bounds40)->Apply(configure);
BENCHMARK(BM_DenseQp_n20_eq10_rows20_bounds40)->Apply(configure);
BENCHMARK(BM_DenseQp_n56_eq3_bounds112)->Apply(configure);

}  // namespace

BENCHMARK_MAIN();
