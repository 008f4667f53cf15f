// Forward kinematics, tip Jacobian and kinematic Hessian of the thesis Baxter (base -> thesis_end_effector),
// side by side with KDL's ChainFkSolverPos_recursive / ChainJntToJacSolver on the same URDF chain.
// Each benchmark cycles through the same 1,000 random configurations. 20 repetitions; the median and the
// p99 (of the 20 repetition means) are reported, and a summary prints the KDL / holotrack ratios.
//   /work/build-kin/bench/kinematics_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/model/urdf.hpp"
#include "support/step_timing.hpp"

#ifdef HOLOTRACK_HAVE_KDL
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#endif

namespace {

using namespace holotrack;
using bench::p99;

const std::string kUrdf = std::string(HOLOTRACK_SOURCE_DIR) + "/models/baxter/baxter_right_arm_thesis.urdf";
constexpr int kConfigurations = 1000;

struct Fixture {
  model::Robot robot = model::load_urdf(kUrdf, {"base", "thesis_end_effector"});
  model::PointOnLink tip = robot.point_on_link("tip", robot.tip_link(), Eigen::Vector3d::Zero());
  std::vector<Eigen::VectorXd> configurations;
  Fixture() {
    std::mt19937 rng(12345);
    for (int k = 0; k < kConfigurations; ++k) {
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

void BM_Fk_holotrack(benchmark::State& state) {
  const Fixture& f = fixture();
  kinematics::Workspace ws(f.robot);
  std::size_t k = 0;
  for (auto _ : state) {
    kinematics::compute_forward(f.robot, f.configurations[k], ws);
    benchmark::DoNotOptimize(ws.base_p_frame_m.data());
    benchmark::ClobberMemory();
    k = k + 1 == f.configurations.size() ? 0 : k + 1;
  }
}

void BM_FkJacobian_holotrack(benchmark::State& state) {
  const Fixture& f = fixture();
  kinematics::Workspace ws(f.robot);
  kinematics::Matrix6X J(6, f.robot.dof());
  std::size_t k = 0;
  for (auto _ : state) {
    kinematics::compute_forward(f.robot, f.configurations[k], ws);
    kinematics::point_jacobian(f.robot, ws, f.tip, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    k = k + 1 == f.configurations.size() ? 0 : k + 1;
  }
}

// The Hessian alone: forward kinematics of every configuration is computed beforehand.
void BM_Hessian_holotrack(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<kinematics::Workspace> spaces;
  for (const auto& q : f.configurations) {
    spaces.emplace_back(f.robot);
    kinematics::compute_forward(f.robot, q, spaces.back());
  }
  const int n = f.robot.dof();
  kinematics::Matrix6X dJ(6, n * n);
  std::size_t k = 0;
  for (auto _ : state) {
    kinematics::point_jacobian_derivatives(f.robot, spaces[k], f.tip, dJ);
    benchmark::DoNotOptimize(dJ.data());
    benchmark::ClobberMemory();
    k = k + 1 == spaces.size() ? 0 : k + 1;
  }
}

void BM_FkJacobianHessian_holotrack(benchmark::State& state) {
  const Fixture& f = fixture();
  kinematics::Workspace ws(f.robot);
  const int n = f.robot.dof();
  kinematics::Matrix6X J(6, n), dJ(6, n * n);
  std::size_t k = 0;
  for (auto _ : state) {
    kinematics::compute_forward(f.robot, f.configurations[k], ws);
    kinematics::point_jacobian(f.robot, ws, f.tip, J);
    kinematics::point_jacobian_derivatives(f.robot, ws, f.tip, dJ);
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(dJ.data());
    benchmark::ClobberMemory();
    k = k + 1 == f.configurations.size() ? 0 : k + 1;
  }
}

#ifdef HOLOTRACK_HAVE_KDL
struct KdlFixture {
  KDL::Chain chain;
  std::vector<KDL::JntArray> configurations;
  KdlFixture() {
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(kUrdf, tree) || !tree.getChain("base", "thesis_end_effector", chain))
      throw std::runtime_error("KDL could not load " + kUrdf);
    for (const auto& q : fixture().configurations) {
      KDL::JntArray a(chain.getNrOfJoints());
      a.data = q;
      configurations.push_back(a);
    }
  }
};

const KdlFixture& kdl_fixture() {
  static const KdlFixture f;
  return f;
}

void BM_Fk_kdl(benchmark::State& state) {
  const KdlFixture& f = kdl_fixture();
  KDL::ChainFkSolverPos_recursive fk(f.chain);
  KDL::Frame frame;
  std::size_t k = 0;
  for (auto _ : state) {
    fk.JntToCart(f.configurations[k], frame);
    benchmark::DoNotOptimize(&frame);
    benchmark::ClobberMemory();
    k = k + 1 == f.configurations.size() ? 0 : k + 1;
  }
}

void BM_FkJacobian_kdl(benchmark::State& state) {
  const KdlFixture& f = kdl_fixture();
  KDL::ChainFkSolverPos_recursive fk(f.chain);
  KDL::ChainJntToJacSolver jac(f.chain);
  KDL::Frame frame;
  KDL::Jacobian J(f.chain.getNrOfJoints());
  std::size_t k = 0;
  for (auto _ : state) {
    fk.JntToCart(f.configurations[k], frame);
    jac.JntToJac(f.configurations[k], J);
    benchmark::DoNotOptimize(&frame);
    benchmark::DoNotOptimize(J.data.data());
    benchmark::ClobberMemory();
    k = k + 1 == f.configurations.size() ? 0 : k + 1;
  }
}
#endif

#define HOLOTRACK_KIN_BENCH(fn)       \
  BENCHMARK(fn)                       \
      ->Repetitions(20)               \
      ->ReportAggregatesOnly(true)    \
      ->ComputeStatistics("p99", p99) \
      ->Unit(benchmark::kNanosecond)

HOLOTRACK_KIN_BENCH(BM_Fk_holotrack);
HOLOTRACK_KIN_BENCH(BM_FkJacobian_holotrack);
HOLOTRACK_KIN_BENCH(BM_Hessian_holotrack);
HOLOTRACK_KIN_BENCH(BM_FkJacobianHessian_holotrack);
#ifdef HOLOTRACK_HAVE_KDL
HOLOTRACK_KIN_BENCH(BM_Fk_kdl);
HOLOTRACK_KIN_BENCH(BM_FkJacobian_kdl);
#endif

// The console output, plus the median and p99 of each benchmark kept for the ratio summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& reports) override {
    for (const auto& r : reports)
      if (r.run_type == Run::RT_Aggregate && !r.error_occurred) {
        stats[r.run_name.function_name][r.aggregate_name] = r.GetAdjustedRealTime();
        stats[r.run_name.function_name]["cpu_" + r.aggregate_name] = r.GetAdjustedCPUTime();
      }
    ConsoleReporter::ReportRuns(reports);
  }
  std::map<std::string, std::map<std::string, double>> stats;  // name -> aggregate -> ns
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  auto get = [&](const std::string& name, const std::string& agg) {
    const auto it = reporter.stats.find(name);
    if (it == reporter.stats.end() || !it->second.count(agg)) return -1.0;
    return it->second.at(agg);
  };
  std::printf("\nSummary: ns per call; p99 is over the 20 repetition means (each a mean over many calls)\n");
  std::printf("%-32s %12s %12s %12s %12s\n", "benchmark", "real median", "real p99", "cpu median", "cpu p99");
  for (const auto& [name, s] : reporter.stats)
    std::printf("%-32s %12.1f %12.1f %12.1f %12.1f\n", name.c_str(), get(name, "median"), get(name, "p99"),
                get(name, "cpu_median"), get(name, "cpu_p99"));
  for (const std::string what : {"Fk", "FkJacobian"}) {
    const double ours = get("BM_" + what + "_holotrack", "median"), kdl = get("BM_" + what + "_kdl", "median");
    const double ours_cpu = get("BM_" + what + "_holotrack", "cpu_median"),
                 kdl_cpu = get("BM_" + what + "_kdl", "cpu_median");
    if (ours > 0 && kdl > 0)
      std::printf("KDL / holotrack, %-12s median ratio %.1fx (real time), %.1fx (cpu time)\n", what.c_str(), kdl / ours,
                  kdl_cpu / ours_cpu);
  }
  // Real time includes the time this process was not running; on a shared, oversubscribed machine (real / cpu
  // well above 1) the CPU time is the measure of the code.
  auto verdict = [&](const std::string& name, const std::string& what, double target_ns) {
    const double real = get(name, "median"), cpu = get(name, "cpu_median");
    if (real <= 0) return;
    std::printf("target %s <= %.0f ns median: real %.1f ns %s, cpu %.1f ns %s (real / cpu = %.2f)\n", what.c_str(),
                target_ns, real, real <= target_ns ? "met" : "MISSED", cpu, cpu <= target_ns ? "met" : "MISSED",
                real / cpu);
  };
  verdict("BM_FkJacobian_holotrack", "FK + tip Jacobian", 150.0);
  verdict("BM_Hessian_holotrack", "kinematic Hessian", 400.0);
  return 0;
}
