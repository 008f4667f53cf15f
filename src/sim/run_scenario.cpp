#include "holotrack/sim/arm_errors.hpp"
#include "holotrack/sim/kinematic_plant.hpp"
#include "holotrack/sim/mujoco_plant.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::sim {
namespace {

// What both simulated plants share: the velocity-loop bandwidth and the measurement model (latency, encoder,
// noise, tip offset, seed).
template <class PlantSettings>
PlantSettings with_measurement(const io::PlantSpec& spec) {
  PlantSettings settings;
  settings.bandwidth_hz = spec.bandwidth_hz;
  settings.latency_s = spec.latency_s;
  settings.encoder_resolution_rad = spec.encoder_resolution_rad;
  settings.angle_noise_rad = spec.angle_noise_rad;
  settings.position_disturbance_m = spec.position_disturbance_m;
  settings.seed = spec.seed;
  return settings;
}

// Passes the rows on under the method's label.
class Labelled final : public LogSink {
 public:
  Labelled(LogSink& sink, std::string label) : sink_(&sink), label_(std::move(label)) {}
  void begin(const LogHeader& header) override {
    LogHeader labelled = header;
    labelled.label = label_;
    sink_->begin(labelled);
  }
  void record(const LogRow& row) override { sink_->record(row); }
  void end(int rows, bool partial) override { sink_->end(rows, partial); }

 private:
  LogSink* sink_;
  std::string label_;
};

// The plant's joints: ideal, the kinematic plant or MuJoCo.
std::unique_ptr<Plant> make_drive(const io::PlantSpec& spec, const model::Robot& robot, double period_s) {
  switch (spec.kind) {
    case io::PlantKind::Ideal: return std::make_unique<IdealPlant>(robot.dof());
    case io::PlantKind::Kinematic: {
      auto settings = with_measurement<KinematicPlantSettings>(spec);
      settings.substeps = spec.substeps;
      return std::make_unique<KinematicPlant>(robot.limits(), settings, period_s);
    }
    case io::PlantKind::Mujoco: {
      auto settings = with_measurement<MujocoPlantSettings>(spec);
      settings.mjcf_path = spec.mjcf_path;
      settings.timestep_s = spec.timestep_s;
      settings.kv = spec.kv;
      settings.gravity_compensation = spec.gravity_compensation;
      return std::make_unique<MujocoPlant>(robot, settings, period_s);
    }
  }
  return std::make_unique<IdealPlant>(robot.dof());
}

ArmErrors arm_errors(const io::PlantSpec& spec) { return {spec.link_error_m, spec.joint_offset_rad, spec.seed}; }

}  // namespace

// The drive, and the arm's kinematics when they have errors (drawn from the plant's seed).
std::unique_ptr<Plant> make_plant(const io::PlantSpec& spec, const model::Robot& robot, double period_s) {
  std::unique_ptr<Plant> plant = make_drive(spec, robot, period_s);
  const ArmErrors errors = arm_errors(spec);
  if (errors.any()) plant->set_arm(std::make_shared<const model::Robot>(perturbed_arm(robot, errors)));
  return plant;
}

std::shared_ptr<const model::Robot> plant_arm(const io::PlantSpec& spec,
                                              const std::shared_ptr<const model::Robot>& robot) {
  const ArmErrors errors = arm_errors(spec);
  return errors.any() ? std::make_shared<const model::Robot>(perturbed_arm(*robot, errors)) : robot;
}

int run(const io::Scenario& scenario, const control::MethodSpec& method, const ControllerFactory& factory,
        LogSink& sink, const Progress& progress, const std::atomic<bool>* stop) {
  const task::TrackingProblem problem = scenario.problem_for(method);
  const auto controller = factory(problem, method);
  const auto plant = make_plant(scenario.plant, *problem.robot, problem.period_s);
  Labelled labelled(sink, method.label);
  return run(problem, *controller, *plant, scenario.start_q, scenario.duration_s, labelled, progress, stop);
}

Log run(const io::Scenario& scenario, const control::MethodSpec& method, const ControllerFactory& factory,
        const Progress& progress, const std::atomic<bool>* stop) {
  LogRecorder recorder;
  run(scenario, method, factory, recorder, progress, stop);
  return std::move(recorder.log());
}

}  // namespace holotrack::sim
