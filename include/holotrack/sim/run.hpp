#pragma once
// The closed loop (thesis Fig. 2.11 / 3.1): theta -> controller.step -> u -> plant.apply(u, T) -> theta',
// sampled at t_k = k T, k = 0 .. N with N = floor(duration / T), one Log row per step.
// Row k holds the state measured at t_k, the command computed from it, and what that command did over
// [t_k, t_k + T]; the plant is advanced after the last row too, so every row is complete.
#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "holotrack/control/constraint_feedback.hpp"
#include "holotrack/control/controller.hpp"
#include "holotrack/control/remote_centre_rows.hpp"
#include "holotrack/control/distance_constraints.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/control/orientation_reference.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/sim/log.hpp"
#include "holotrack/sim/log_sink.hpp"
#include "holotrack/sim/plant.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::sim {

// The loop's buffers for one problem, controller and plant (which must outlive it). A period is made in named
// steps over the loop's state, each filling its part of one LogRow (row()): measure (read the plant), command
// (the controller's step and what it asks of the model at the measured angles), observe (the arm at the true
// angles), predict (the end of the period as the controller sees it), advance (the plant one period and what the
// arm did). Recording the row (into a Log or any LogSink) is apart from making it. "The arm" is the plant's own
// kinematics when it has them (Plant::arm(): link-length and zero-offset errors), else the problem's robot; the
// controller, command() and predict() always use the problem's robot (docs/outputs.md lists which column is which).
class ClosedLoop {
 public:
  ClosedLoop(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant);  // allocates
  // A new run at theta0: resets controller and plant, u_prev = 0. The header of its log (rows for duration_s);
  // throws holotrack::Error naming duration_s when the row count overflows an int.
  LogHeader reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s);
  // reset, and a log sized for duration_s with its metadata filled.
  Log start(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s);
  // Row `row` at t = row T: measure, command, observe, predict, advance; the result in row(). No allocation, no throw.
  void step(int row) noexcept;
  const LogRow& row() const { return row_; }
  // step(row), recorded into column `row` of the log.
  void step(Log& log, int row) noexcept;
  double period_s() const { return period_s_; }

 private:
  void measure(double t_s) noexcept;
  void command(double t_s) noexcept;
  void observe(double t_s) noexcept;
  void predict(double t_s) noexcept;
  void advance() noexcept;
  using ConstrainedRows = std::vector<manipulability::ConstrainedJacobian>;
  static void compute_constraint_velocity(ConstrainedRows& rows, const kinematics::Workspace& kin,
                                          const Eigen::VectorXd& joint_velocity,
                                          Eigen::Ref<Eigen::VectorXd> out) noexcept;
  void compute_indexes(const kinematics::Workspace& kin, double& w_b, double& w_r) noexcept;
  ConstrainedRows& arm_constrained() noexcept { return arm_problem_ ? arm_constrained_ : constrained_; }

  const task::TrackingProblem* problem_;
  control::Controller* controller_;
  Plant* plant_;
  double period_s_;
  int n_, m_;
  std::optional<task::TrackingProblem> arm_problem_;  // the problem on the plant's arm, when it has its own
  const task::TrackingProblem* arm_;                  // arm_problem_, or problem_: what the arm is
  kinematics::Workspace kin_;                         // the frames of either robot (they have the same joints)
  ConstrainedRows constrained_;                       // the model's (v_c, v_c,end)
  ConstrainedRows arm_constrained_;                   // the arm's, with arm_problem_ (v_c,plant, w_b, w_r)
  control::ConstraintDrift drift_;                    // of the arm at the true angles, for the log
  std::optional<control::RemoteCentreRows> rcm_rows_;
  manipulability::GramVolume tip_volume_;
  kinematics::Matrix6X tip_jacobian_;
  control::Command command_;
  control::OrientationReference
      orientation_;  // full pose: phi_d(t), held from the measured start like the controllers'
  Eigen::Vector3d rpy_d_, rpy_rate_;
  control::DistanceConstraints distances_;  // obstacles: the distances logged at true theta
  LogRow row_;                              // the period in progress
  bool exact_measurement_ = false;          // theta_meas == theta_true this period (kin_ is then at both)
  Eigen::VectorXd u_prev_, theta_next_, velocity_, vd_work_;
  Eigen::Vector3d tip_offset_m_, pd_, pd_dot_;
};

// Progress of a run: (rows done, rows total). Called once per row; keep it cheap.
using Progress = std::function<void(int, int)>;

// Runs the loop from theta0 for duration_s. When `stop` is given and becomes true, the loop ends after the
// step in progress (it is read between steps, never inside one) and returns the rows done, marked partial.
Log run(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant,
        const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s, const Progress& progress = {},
        const std::atomic<bool>* stop = nullptr);
// The same loop into a sink: sink.begin(header), sink.record(row) for every row as it is made, then
// sink.end(rows, partial). Returns the rows recorded. Errors of the sink propagate (the sink is left unended).
int run(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant,
        const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s, LogSink& sink,
        const Progress& progress = {}, const std::atomic<bool>* stop = nullptr);

// Builds a controller for a method; the default is control::make_controller (default_controller_factory()).
using ControllerFactory =
    std::function<std::unique_ptr<control::Controller>(const task::TrackingProblem&, const control::MethodSpec&)>;
ControllerFactory default_controller_factory();

// The plant of a scenario, for control period period_s (allocates; throws holotrack::Error on bad settings).
std::unique_ptr<Plant> make_plant(const io::PlantSpec& spec, const model::Robot& robot, double period_s);
// The arm a plant of spec moves: robot with the plant's link-length and zero-offset errors (arm_errors.hpp) drawn
// from its seed, or robot itself when it has none: the arm make_plant gives its plant, which the report draws.
std::shared_ptr<const model::Robot> plant_arm(const io::PlantSpec& spec,
                                              const std::shared_ptr<const model::Robot>& robot);

// Indices of the scenario's method blocks that `names` select: a name is a method type ("kc", "qp", "sqp") or a
// block label; no names select every block. Throws holotrack::Error({"", 0, key}, ...) naming the labels when a
// name matches no block.
std::vector<std::size_t> select_methods(const io::Scenario& scenario, const std::vector<std::string>& names,
                                        const std::string& key = "--method");

// One method of a scenario: scenario.problem_for(method) (the method's own period T when it has one, thesis 4.2:
// QP ran at 0.012 s), a controller from the factory, make_plant, run from scenario.start_q for
// scenario.duration_s. The log's label is the method's.
Log run(const io::Scenario& scenario, const control::MethodSpec& method, const ControllerFactory& factory,
        const Progress& progress = {}, const std::atomic<bool>* stop = nullptr);
int run(const io::Scenario& scenario, const control::MethodSpec& method, const ControllerFactory& factory,
        LogSink& sink, const Progress& progress = {}, const std::atomic<bool>* stop = nullptr);

// The header a run of one method of a scenario will have, before it runs (its columns and rows; the controller's
// and plant's names are left empty). Throws holotrack::Error like ClosedLoop::reset.
LogHeader log_header(const task::TrackingProblem& problem, double duration_s);

}  // namespace holotrack::sim
