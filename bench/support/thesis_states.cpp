#include "support/thesis_states.hpp"

#include <numbers>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/model/urdf.hpp"
#include "holotrack/sim/kinematic_plant.hpp"

namespace holotrack::bench {

task::TrackingProblem thesis_4_5_problem(double period_s) {
  using std::numbers::pi;
  task::TrackingProblem p;
  p.robot = std::make_shared<const model::Robot>(
      model::load_urdf(std::string(HOLOTRACK_SOURCE_DIR) + "/models/baxter/baxter_right_arm_thesis.urdf",
                       {"base", "thesis_end_effector"}));
  p.tip = p.robot->point_on_link("tip", "thesis_end_effector", Eigen::Vector3d::Zero());
  p.period_s = period_s;
  p.constraint_feedback_per_s = 0.0;  // the thesis' law (eqs 3.8, 3.28b, 3.84b): no constraint feedback
  task::HolonomicConstraint c;
  c.name = "plane";
  c.point = p.robot->point_on_frame("c", 4, Eigen::Vector3d(0.05, 0.0, 0.0));
  c.D = Eigen::MatrixXd::Zero(1, 6);
  c.D(0, 0) = 1.0;
  c.vd = task::ConstraintVelocity::zero(1);
  p.constraints.push_back(c);
  Eigen::VectorXd q(7);
  q << pi / 6, -pi / 6, pi / 3, pi / 4, -pi / 3, pi / 4, 0.0;
  kinematics::Workspace ws(*p.robot);
  kinematics::compute_forward(*p.robot, q, ws);
  p.trajectory = std::make_shared<task::SinusoidTrajectory>(
      task::SinusoidTrajectory::thesis_4_9(kinematics::point_position_m(ws, p.tip)));
  return p;
}

std::vector<LoopState> record_loop(control::Controller& controller, const task::TrackingProblem& problem,
                                   const Eigen::VectorXd& start, int steps) {
  std::vector<LoopState> states;
  Eigen::VectorXd theta = start, u = Eigen::VectorXd::Zero(problem.dof());
  control::Command cmd(problem.dof());
  for (int k = 0; k < steps; ++k) {
    const double t = k * problem.period_s;
    states.push_back({theta, t, u});
    controller.step(theta, t, u, cmd);
    u = cmd.u;
    theta += u * problem.period_s;
  }
  return states;
}

std::vector<LoopState> record_plant_states(control::Controller& controller, const task::TrackingProblem& problem,
                                           sim::Plant& plant, int steps) {
  using std::numbers::pi;
  Eigen::VectorXd start(7);
  start << pi / 6, -pi / 6, pi / 3, pi / 4, -pi / 3, pi / 4, 0.0;  // Table 4.2
  plant.reset(start);
  std::vector<LoopState> states;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(problem.dof());
  control::Command cmd(problem.dof());
  for (int k = 0; k < steps; ++k) {
    const double t = k * problem.period_s;
    states.push_back({plant.measured_theta(), t, u});
    controller.step(plant.measured_theta(), t, u, cmd);
    u = cmd.u;
    plant.apply(u, problem.period_s);
  }
  return states;
}

std::vector<LoopState> record_states(control::Controller& controller, const task::TrackingProblem& problem, int steps) {
  using std::numbers::pi;
  Eigen::VectorXd start(7);
  start << pi / 6, -pi / 6, pi / 3, pi / 4, -pi / 3, pi / 4, 0.0;  // Table 4.2
  return record_loop(controller, problem, start, steps);
}

control::MethodSpec horizon_example_method(int horizon, double tolerance, double horizon_metric) {
  control::MethodSpec m;
  m.label = "sqp";
  m.kind = control::MethodKind::Sqp;
  m.sqp.alpha = 0.9;
  m.sqp.epsilon_radps = 0.1;
  m.sqp.horizon = horizon;
  m.sqp.tolerance = tolerance;
  if (horizon > 1) m.sqp.smoothing_weight = 0.01;
  m.sqp.horizon_metric = horizon_metric;
  return m;
}

std::vector<LoopState> record_horizon_example_plant_states(control::Controller& controller,
                                                           const task::TrackingProblem& problem, int steps) {
  sim::KinematicPlantSettings plant;  // examples/horizon_scleronomic.yaml
  plant.bandwidth_hz = 10.0;
  plant.substeps = 10;
  plant.latency_s = 0.01;
  plant.encoder_resolution_rad = 3.835e-4;
  sim::KinematicPlant arm(problem.robot->limits(), plant, problem.period_s);
  return record_plant_states(controller, problem, arm, steps);
}

}  // namespace holotrack::bench
