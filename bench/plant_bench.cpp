// One control period of each plant on the thesis' Baxter (T = 0.05 s, the 4.5 plant settings: 10 Hz, 10 ms
// latency, 14-bit encoders): the kinematic plant's exact lag over 10 sub-steps against MuJoCo's dynamics over
// 50 steps of 1 ms. Arguments: none. Run:
//   build/bench/plant_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <numbers>

#include "holotrack/model/urdf.hpp"
#include "holotrack/sim/kinematic_plant.hpp"
#include "holotrack/sim/mujoco_plant.hpp"

namespace {

using namespace holotrack;

const model::Robot& baxter() {
  static const model::Robot robot =
      model::load_urdf(std::string(HOLOTRACK_SOURCE_DIR) + "/models/baxter/baxter_right_arm_thesis.urdf",
                       {"base", "thesis_end_effector"});
  return robot;
}

Eigen::VectorXd start() {
  using std::numbers::pi;
  Eigen::VectorXd q(7);
  q << pi / 6, -pi / 6, pi / 3, pi / 4, -pi / 3, pi / 4, 0.0;
  return q;
}

template <class Plant>
void run_periods(benchmark::State& state, Plant& plant) {
  const double T = 0.05;
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(7, 0.05, -0.05);
  plant.reset(start());
  int k = 0;
  for (auto _ : state) {
    if (++k == 200) {  // 10 s of motion, then back to the start
      plant.reset(start());
      k = 0;
    }
    plant.apply(u, T);
    benchmark::DoNotOptimize(plant.true_theta().data());
  }
}

void BM_KinematicPlantPeriod(benchmark::State& state) {
  sim::KinematicPlantSettings s;
  s.latency_s = 0.01;
  s.encoder_resolution_rad = 3.835e-4;
  sim::KinematicPlant plant(baxter().limits(), s, 0.05);
  run_periods(state, plant);
}
BENCHMARK(BM_KinematicPlantPeriod);

void BM_MujocoPlantPeriod(benchmark::State& state) {
  sim::MujocoPlantSettings s;
  s.mjcf_path = std::string(HOLOTRACK_SOURCE_DIR) + "/models/baxter/baxter_right_arm_thesis.xml";
  s.latency_s = 0.01;
  s.encoder_resolution_rad = 3.835e-4;
  sim::MujocoPlant plant(baxter(), s, 0.05);
  run_periods(state, plant);
}
BENCHMARK(BM_MujocoPlantPeriod);

}  // namespace

BENCHMARK_MAIN();
