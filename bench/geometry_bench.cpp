// Distance queries and the QP step with distance constraints.
// 1. One body-capsule-to-obstacle distance: holotrack's closed form (geometry::body_distance) against FCL
//    (geometry::FclDistance on prebuilt objects, GST_INDEP), over 1024 random separated poses of the body.
// 2. One QP step of examples/obstacle.yaml (minimum-norm QP, k_1 = 6/s) at the 400 states of its own closed loop,
//    with the velocity dampers enforced and, on the same states, with obstacles.enforce: false.
//   build/bench/geometry_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <random>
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
    const Eigen::VectorXd u_prev = k > 0 ? Eigen::VectorXd(log.u_radps.col(k - 1)) : Eigen::VectorXd::Zero(s.problem.dof());
    const Eigen::VectorXd theta = log.theta_rad.col(k);
    timer.time([&] { controller->step(theta, log.t_s[k], u_prev, cmd); });
    benchmark::DoNotOptimize(cmd.u.data());
    k = (k + 1) % log.rows();
  }
  timer.report(state);
}

// range(0): 1 dampers enforced, 0 distances not enforced (the plain QP on the same states)
BENCHMARK(qp_obstacle_step)->Arg(1)->Arg(0)->Repetitions(5)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace holotrack::bench

BENCHMARK_MAIN();
