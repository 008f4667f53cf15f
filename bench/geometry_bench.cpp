// Distance queries and the QP and SQP steps with distance constraints.
// 1. One body-capsule-to-obstacle distance: holotrack's closed form (geometry::body_distance) against FCL
//    (geometry::FclDistance on prebuilt objects, GST_INDEP), over 1024 random separated poses of the body.
// 2. One QP step of examples/obstacle.yaml (minimum-norm QP, k_1 = 6/s) at the 400 states of its own closed loop,
//    with the velocity dampers enforced and, on the same states, with obstacles.enforce: false.
// 3. One SQP step of the same example with the distance inequalities d(theta + uT) >= d_s (its sqp blocks: alpha =
//    0.5, smoothing 0.1, tolerance 1e-8), holotrack's own backend against NLopt's SLSQP, both at the 401 states of
//    the own SQP's closed loop, and the own backend on the same states with obstacles.enforce: false; state_*_us
//    are taken over the fastest pass at each state (without the shared machine's preemptions).
//   build/bench/geometry_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "holotrack/control/method.hpp"
#include "holotrack/geometry/fcl_distance.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"
#include "support/step_timing.hpp"

namespace holotrack::bench {
namespace {

geometry::Shape shape_of(int kind) {
  if (kind == 0) return geometry::Sphere{Eigen::Vector3d(0.1, 0.3, 0.0), 0.05};
  if (kind == 1) return geometry::Capsule{Eigen::Vector3d(0.0, 0.3, -0.1), Eigen::Vector3d(0.2, 0.3, 0.1), 0.05};
  return geometry::Plane{Eigen::Vector3d::UnitZ(), -0.4};
}

// 1024 poses of a 0.3 m body capsule (FCL's length is fixed) separated from the shape by at least 1 mm: FCL 0.7.0
// aborts on an assertion (distance-inl.h:177) for some overlapping capsule pairs (docs/obstacles.md).
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> body_poses(const geometry::Shape& shape) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  while (out.size() < 1024) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    const Eigen::Vector3d q = p + 0.3 * axis.normalized();
    if (geometry::body_distance(p, q, 0.02, shape).distance_m > 1e-3) out.emplace_back(p, q);
  }
  return out;
}

void closed_form_distance(benchmark::State& state) {
  const geometry::Shape shape = shape_of(static_cast<int>(state.range(0)));
  const auto poses = body_poses(shape);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto n = geometry::body_distance(poses[k].first, poses[k].second, 0.02, shape);
    benchmark::DoNotOptimize(n.distance_m);
    k = (k + 1) % poses.size();
  }
}

void fcl_distance(benchmark::State& state) {
  const geometry::Shape shape = shape_of(static_cast<int>(state.range(0)));
  const auto poses = body_poses(shape);
  geometry::FclDistance query(shape, 0.02, 0.3);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(query.distance(poses[k].first, poses[k].second));
    k = (k + 1) % poses.size();
  }
}

// range(0): 0 sphere, 1 capsule, 2 plane
BENCHMARK(closed_form_distance)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kNanosecond);
BENCHMARK(fcl_distance)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kNanosecond);

void qp_obstacle_step(benchmark::State& state) {
  const std::string path = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/obstacle.yaml";
  const io::Scenario recorded = io::load_scenario(path);
  const sim::Log log = sim::run(recorded, recorded.methods.front(), sim::default_controller_factory());
  const bool enforce = state.range(0) == 1;
  const io::Scenario s = io::load_scenario(path, {{"obstacles.enforce", enforce ? "true" : "false"}});
  auto controller = control::make_controller(s.problem, s.methods.front());
  control::Command cmd(s.problem.dof());
  StepTimer timer(1 << 20);
  int k = 0;
  for (auto _ : state) {
    const Eigen::VectorXd u_prev =
        k > 0 ? Eigen::VectorXd(log.u_radps.col(k - 1)) : Eigen::VectorXd::Zero(s.problem.dof());
    const Eigen::VectorXd theta = log.theta_rad.col(k);
    timer.time([&] { controller->step(theta, log.t_s[k], u_prev, cmd); });
    benchmark::DoNotOptimize(cmd.u.data());
    k = (k + 1) % log.rows();
  }
  timer.report(state);
}

// range(0): 1 dampers enforced, 0 distances not enforced (the plain QP on the same states)
BENCHMARK(qp_obstacle_step)->Arg(1)->Arg(0)->Repetitions(5)->Unit(benchmark::kMicrosecond);

const control::MethodSpec& method_named(const io::Scenario& s, const std::string& label) {
  for (const auto& m : s.methods)
    if (m.label == label) return m;
  throw std::runtime_error("examples/obstacle.yaml has no method " + label);
}

void sqp_obstacle_step(benchmark::State& state) {
  const std::string path = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/obstacle.yaml";
  const io::Scenario recorded = io::load_scenario(path);
  const sim::Log log = sim::run(recorded, method_named(recorded, "sqp"), sim::default_controller_factory());
  const int variant = static_cast<int>(state.range(0));
  const io::Scenario s = io::load_scenario(path, {{"obstacles.enforce", variant == 2 ? "false" : "true"}});
  auto controller = control::make_controller(s.problem, method_named(s, variant == 1 ? "sqp_nlopt" : "sqp"));
  control::Command cmd(s.problem.dof());
  const int n = s.problem.dof();
  Eigen::VectorXd u_prev = Eigen::VectorXd::Zero(n), theta(n);
  StepTimer timer(1 << 20);
  // The fastest of the passes over each state: a step's cost without the preemptions of a shared machine, whose
  // 4 ms time slices otherwise set the p99 (every pass runs the same states from the same warm start).
  std::vector<double> fastest_us(static_cast<std::size_t>(log.rows()), std::numeric_limits<double>::infinity());
  int k = 0, infeasible = 0, steps = 0;
  for (auto _ : state) {
    if (k > 0)
      u_prev = log.u_radps.col(k - 1);
    else
      u_prev.setZero();
    theta = log.theta_rad.col(k);
    const auto start = std::chrono::steady_clock::now();
    timer.time([&] { controller->step(theta, log.t_s[k], u_prev, cmd); });
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    fastest_us[static_cast<std::size_t>(k)] = std::min(fastest_us[static_cast<std::size_t>(k)], us);
    benchmark::DoNotOptimize(cmd.u.data());
    infeasible += cmd.info.status == control::StepStatus::Infeasible;
    ++steps;
    k = (k + 1) % log.rows();
  }
  timer.report(state);
  state.counters["infeasible_share"] = steps > 0 ? double(infeasible) / steps : 0.0;
  std::erase_if(fastest_us, [](double v) { return !std::isfinite(v); });
  if (!fastest_us.empty()) {
    std::sort(fastest_us.begin(), fastest_us.end());
    auto at = [&](double q) { return fastest_us[static_cast<std::size_t>(q * double(fastest_us.size() - 1))]; };
    state.counters["state_median_us"] = at(0.5);
    state.counters["state_p99_us"] = at(0.99);
    state.counters["state_max_us"] = fastest_us.back();
  }
}

// range(0): 0 own backend, 1 NLopt SLSQP (both with the inequalities), 2 own backend with obstacles.enforce: false
BENCHMARK(sqp_obstacle_step)->Arg(0)->Arg(1)->Arg(2)->Repetitions(5)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace holotrack::bench

BENCHMARK_MAIN();
