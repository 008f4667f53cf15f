// Scaling study: one control step of each method on synthetic redundant chains (bench/support/synthetic_chain.hpp)
// of n = 7, 14, 28, 56 joints with m = 1, 2, 3 constraint rows, at the states of a 5 s closed loop (100 periods of
// 0.05 s) of the eq 4.9 sinusoid. Per-step median and p99 (bench/support/step_timing.hpp), and the same over the
// steps 10.. of each pass (steady_median_us, steady_p99_us; the controller's own solve_us): each pass starts
// from a reset controller, whose cold quasi-Newton model costs the SQP up to max_iterations at n = 56.
//   kc         KC (Table 3.4) with the w_r gradient push k_r = 1; KC takes constraints on one link only, so its m
//              rows sit on one link (n/2): its states come from its own loop.
//   qp         QP (eqs 3.27-3.28) with alpha_b = 0.1, alpha_r = 0.9 and exact derivatives (the finite-difference
//              Hessian of eq 3.26 takes 2 n^2 evaluations of W: ~0.1 s per step at n = 56).
//   sqp        own SQP (alpha = 0.9, epsilon = 0.5 rad/s, tolerance 1e-10);  sqp_nlopt  NLopt's SLSQP, same problem.
// qp, sqp and sqp_nlopt share the states of the own SQP's loop, with m constraints of one row at links n/3, n/2,
// 2n/3. scripts/plot_scaling.py reads --benchmark_format=json output and fits time ~ n^p per method and m.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <vector>
#include <string>
#include <tuple>

#include "holotrack/control/method.hpp"
#include "holotrack/error.hpp"
#include "support/step_timing.hpp"
#include "support/synthetic_chain.hpp"

namespace holotrack::bench {
namespace {

constexpr int kStates = 100;

control::MethodSpec method_spec(const std::string& name) {
  control::MethodSpec spec;
  spec.label = name;
  if (name == "kc") {
    spec.kind = control::MethodKind::Kc;
    spec.kc.k_r = 1.0;
  } else if (name == "qp") {
    spec.kind = control::MethodKind::Qp;
    spec.qp.alpha_b = 0.1;
    spec.qp.alpha_r = 0.9;
    spec.qp.derivatives = control::QpDerivatives::Exact;
  } else {
    spec.kind = control::MethodKind::Sqp;
    spec.sqp.alpha = 0.9;
    spec.sqp.epsilon_radps = 0.5;
    spec.sqp.tolerance = 1e-10;
    spec.sqp.backend = name == "sqp_nlopt" ? control::SqpBackend::NloptSlsqp : control::SqpBackend::Own;
  }
  return spec;
}

ConstraintLayout layout_of(const std::string& method) {
  return method == "kc" ? ConstraintLayout::OneLink : ConstraintLayout::SeparateLinks;
}

// The closed-loop states of a problem, recorded once per (n, m, layout): by KC for one-link problems, by the
// own SQP otherwise.
const std::vector<LoopState>& states_for(int n, int m, ConstraintLayout layout) {
  static std::map<std::tuple<int, int, int>, std::vector<LoopState>> cache;
  const auto key = std::make_tuple(n, m, static_cast<int>(layout));
  auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  const auto problem = synthetic_problem(n, m, layout);
  auto recorder = control::make_controller(problem, method_spec(layout == ConstraintLayout::OneLink ? "kc" : "sqp"));
  return cache.emplace(key, record_loop(*recorder, problem, synthetic_start(n), kStates)).first->second;
}

void scaling_step(benchmark::State& state, const std::string& method, int n, int m) {
  const ConstraintLayout layout = layout_of(method);
  const auto problem = synthetic_problem(n, m, layout);
  std::unique_ptr<control::Controller> controller;
  try {
    controller = control::make_controller(problem, method_spec(method));
  } catch (const Error& e) {  // e.g. the QP's dense n x n eigendecomposition is limited to 32 joints
    state.SkipWithError(e.what());
    return;
  }
  const auto& states = states_for(n, m, layout);
  control::Command cmd(n);
  StepTimer timer;
  std::vector<double> steady_us;  // steps 10.. of each pass: past the cold start of the quasi-Newton model
  steady_us.reserve(static_cast<std::size_t>(state.max_iterations));
  std::size_t k = 0;
  long iterations = 0, solved = 0, steps = 0;
  for (auto _ : state) {
    const LoopState& s = states[k];
    if (k == 0) controller->reset();  // each pass over the loop starts cold, as the loop itself did
    timer.time([&] { controller->step(s.theta, s.t_s, s.u_prev, cmd); });
    benchmark::DoNotOptimize(cmd.u.data());
    if (k >= 10) steady_us.push_back(cmd.info.solve_us);
    iterations += cmd.info.iterations;
    solved += cmd.info.status == control::StepStatus::Solved;
    ++steps;
    k = (k + 1) % states.size();
  }
  timer.report(state);
  if (!steady_us.empty()) {
    std::sort(steady_us.begin(), steady_us.end());
    auto at = [&](double q) { return steady_us[static_cast<std::size_t>(q * double(steady_us.size() - 1))]; };
    state.counters["steady_median_us"] = at(0.5);
    state.counters["steady_p99_us"] = at(0.99);
  }
  state.counters["n"] = n;
  state.counters["m"] = m;
  state.counters["iterations"] = double(iterations) / double(steps);
  state.counters["solved_fraction"] = double(solved) / double(steps);
}

void register_all() {
  for (const char* method : {"kc", "qp", "sqp", "sqp_nlopt"}) {
    for (int n : {7, 14, 28, 56}) {
      for (int m : {1, 2, 3}) {
        const std::string name =
            std::string("scaling/") + method + "/n:" + std::to_string(n) + "/m:" + std::to_string(m);
        const int passes = std::string(method) == "sqp_nlopt" ? 2 : 10;
        benchmark::RegisterBenchmark(name.c_str(), scaling_step, std::string(method), n, m)
            ->Iterations(passes * kStates)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace
}  // namespace holotrack::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  holotrack::bench::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
