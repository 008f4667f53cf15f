// Yoshikawa manipulability of the thesis Baxter tip (eq 2.49) with its analytic gradient, including the
// kinematics it needs (compute_forward + point_jacobian + point_jacobian_derivatives), at 500 random
// configurations cycled in order. Every call is timed on its own (steady_clock, its overhead reported
// as clock_ns and not subtracted); the counters median_ns and p99_ns are over those per-call times.
// Google Benchmark's own time column is the mean per call, clock reads included.
//   /work/build-manip/bench/manipulability_bench --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "holotrack/model/urdf.hpp"

namespace {

using namespace holotrack;
using Clock = std::chrono::steady_clock;

const std::string kUrdf = std::string(HOLOTRACK_SOURCE_DIR) + "/models/baxter/baxter_right_arm_thesis.urdf";
constexpr int kConfigurations = 500;

struct Fixture {
  model::Robot robot = model::load_urdf(kUrdf, {"base", "thesis_end_effector"});
  model::PointOnLink tip = robot.point_on_link("tip", robot.tip_link(), Eigen::Vector3d::Zero());
  std::vector<Eigen::VectorXd> configurations;
  Fixture() {
    std::mt19937 rng(2024);
    for (int c = 0; c < kConfigurations; ++c) {
      Eigen::VectorXd q(robot.dof());
      for (int i = 0; i < robot.dof(); ++i)
        q[i] = std::uniform_real_distribution<double>(robot.limits().position_lower[i],
                                                      robot.limits().position_upper[i])(rng);
      configurations.push_back(q);
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

double clock_overhead_ns() {
  std::vector<double> d;
  for (int i = 0; i < 10000; ++i) {
    const auto t0 = Clock::now();
    const auto t1 = Clock::now();
    d.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  return quantile(d, 0.5);
}

// Runs call(q) per iteration, each timed alone; reports median and p99 per call.
template <typename Call>
void timed_loop(benchmark::State& state, Call&& call) {
  const Fixture& f = fixture();
  std::vector<double> ns;
  ns.reserve(1 << 22);
  std::size_t c = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = f.configurations[c];
    c = c + 1 == f.configurations.size() ? 0 : c + 1;
    const auto t0 = Clock::now();
    const double w = call(q);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(w);
    if (ns.size() < ns.capacity()) ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  state.counters["median_ns"] = quantile(ns, 0.5);
  state.counters["p99_ns"] = quantile(ns, 0.99);
  state.counters["clock_ns"] = clock_overhead_ns();
}

// The headline: w and dw/dq of the tip position (3 rows), kinematics included.
void BM_TipPositionWithGradient(benchmark::State& state) {
  const Fixture& f = fixture();
  kinematics::Workspace kin(f.robot);
  manipulability::ManipulabilityWorkspace ws(3, f.robot.dof());
  Eigen::VectorXd grad(f.robot.dof());
  timed_loop(state, [&](const Eigen::VectorXd& q) {
    const double w =
        manipulability::point_manipulability(f.robot, q, kin, f.tip, manipulability::JacobianRows::Position, grad, ws);
    benchmark::DoNotOptimize(grad.data());
    return w;
  });
}
BENCHMARK(BM_TipPositionWithGradient);

// The same for the full pose (6 rows).
void BM_TipPoseWithGradient(benchmark::State& state) {
  const Fixture& f = fixture();
  kinematics::Workspace kin(f.robot);
  manipulability::ManipulabilityWorkspace ws(6, f.robot.dof());
  Eigen::VectorXd grad(f.robot.dof());
  timed_loop(state, [&](const Eigen::VectorXd& q) {
    const double w =
        manipulability::point_manipulability(f.robot, q, kin, f.tip, manipulability::JacobianRows::Pose, grad, ws);
    benchmark::DoNotOptimize(grad.data());
    return w;
  });
}
BENCHMARK(BM_TipPoseWithGradient);

// w alone (forward kinematics + Jacobian + QR), no derivative term.
void BM_TipPositionValueOnly(benchmark::State& state) {
  const Fixture& f = fixture();
  kinematics::Workspace kin(f.robot);
  manipulability::ManipulabilityWorkspace ws(3, f.robot.dof());
  Eigen::VectorXd none;
  timed_loop(state, [&](const Eigen::VectorXd& q) {
    return manipulability::point_manipulability(f.robot, q, kin, f.tip, manipulability::JacobianRows::Position, none,
                                                ws);
  });
}
BENCHMARK(BM_TipPositionValueOnly);

// The kinematics part alone (what the gradient needs), to split the headline.
void BM_TipKinematicsOnly(benchmark::State& state) {
  const Fixture& f = fixture();
  kinematics::Workspace kin(f.robot);
  kinematics::Matrix6X J(6, f.robot.dof()), dJ(6, f.robot.dof() * f.robot.dof());
  timed_loop(state, [&](const Eigen::VectorXd& q) {
    kinematics::compute_forward(f.robot, q, kin);
    kinematics::point_jacobian(f.robot, kin, f.tip, J);
    kinematics::point_jacobian_derivatives(f.robot, kin, f.tip, dJ);
    benchmark::DoNotOptimize(dJ.data());
    return J(0, 0);
  });
}
BENCHMARK(BM_TipKinematicsOnly);

}  // namespace

BENCHMARK_MAIN();
