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
#include "holotrack/sim/plant.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::sim {

// One closed-loop run, column k = row k (struct of arrays, sized once). Units in the names; m = total
// constraint rows (stacked in the order of problem.constraints), n = joints.
struct Log {
  Log(int rows, int dof, int constraint_rows, bool remote_centre = false);
  bool has_remote_centre() const { return rcm_error_m.size() > 0; }
  int rows() const { return static_cast<int>(t_s.size()); }
  int dof() const { return static_cast<int>(theta_rad.rows()); }
  int constraint_rows() const { return static_cast<int>(vc.rows()); }

  // What ran.
  std::string label;       // method label (scenario) or controller name
  std::string controller;  // Controller::name()
  std::string plant;       // Plant::name()
  double period_s = 0.0;
  std::vector<std::string> joint_names;
  Eigen::VectorXd velocity_max;  // the limits the commands are measured against (n)

  Eigen::VectorXd t_s;
  Eigen::Matrix3Xd pd_m;           // desired tip position p_d(t_k), base frame
  Eigen::Matrix3Xd pe_m;           // tip of the arm: FK(true theta) + the plant's tip offset
  Eigen::Matrix3Xd pm_m;           // tip the controller sees: FK(measured theta)
  Eigen::Matrix3Xd e_m;            // e = p_d - p_e (eq 2.32), what the metrics integrate
  Eigen::Matrix3Xd d_m;            // the plant's tip accuracy offset (0 for the ideal plant): p_e = FK(true theta) + d
  Eigen::MatrixXd vc;              // D V_c = A(theta_meas) u: constraint velocity at the algorithm level (eq 2.43)
  Eigen::MatrixXd vc_end;          // A(theta_meas + u T) u: at the end of the period, where SQP meets eq 3.84b
  Eigen::MatrixXd vc_plant;        // A(theta_mid) (theta_true(t_k+T) - theta_true(t_k)) / T: what the arm did
  Eigen::MatrixXd vd;              // v_d(t_k)
  Eigen::MatrixXd drift;           // drift of each constraint point along D at true theta (control::ConstraintDrift;
                                   // m, or rad for rotation rows), reference started at the true start pose
  Eigen::VectorXd rcm_error_m;     // distance of the trocar from the tool shaft at true theta (empty without an RCM)
  Eigen::VectorXd w_b, w_r;        // eqs 2.68-2.69 of the first constraint at true theta; without constraints
                                   // both are w(S J_e) of the tip (J_r = S J_e when m = 0)
  Eigen::MatrixXd theta_rad;       // true joint angles (n x rows)
  Eigen::MatrixXd theta_meas_rad;  // measured joint angles
  Eigen::MatrixXd u_radps;         // commands
  std::vector<control::StepStatus> status;
  Eigen::VectorXi iterations;
  Eigen::VectorXd solve_us;
  Eigen::VectorXd tracking_residual_m, constraint_residual;  // StepInfo
  std::vector<unsigned char> guard_clipped;                  // 0 / 1
  Eigen::VectorXd min_joint_margin_rad;  // min_i min(theta_i - lower_i, upper_i - theta_i), true theta
  // Full pose only (0 columns when position-only): desired RPY phi_d(t_k) (Z-Y-X, eq 2.8), the tip's RPY at true
  // theta, their wrapped difference e_o = wrap(phi_d - phi) and the rotation angle between the two orientations.
  Eigen::Matrix3Xd rpy_d_rad, rpy_e_rad, e_rpy_rad;
  Eigen::VectorXd angle_error_rad;
  bool has_orientation() const { return angle_error_rad.size() > 0; }
  // Distance constraints (0 rows without obstacles): signed distance of every (body, obstacle) pair at true theta,
  // named as its log column (task::ObstacleSet::pair_name), and the d_min the constraints keep.
  Eigen::MatrixXd distance_m;
  std::vector<std::string> distance_names;
  double min_distance_m = 0.0;
  bool partial = false;                  // stopped before its last row (keep_rows); every kept row is complete
};

// Keeps the first `rows` rows of every column (0 < rows <= log.rows()) and marks the log partial
// (src/sim/partial_log.cpp). Allocates: called once, after a stop request.
void keep_rows(Log& log, int rows);

// Rows of a run: floor(duration / T + 1e-9) + 1 (t = 0 and t = duration both logged when T divides it).
int row_count(double duration_s, double period_s);

// The loop's buffers for one problem, controller and plant (which must outlive it).
class ClosedLoop {
 public:
  ClosedLoop(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant);  // allocates
  // A new run at theta0: resets controller and plant, u_prev = 0. A log sized for duration_s, metadata filled.
  Log start(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s);
  // Row `row` at t = row T: measure, command, record, advance the plant one period. No allocation, no throw.
  void step(Log& log, int row) noexcept;
  double period_s() const { return period_s_; }

 private:
  void compute_constraint_velocity(const kinematics::Workspace& kin, const Eigen::VectorXd& joint_velocity,
                                   Eigen::Ref<Eigen::VectorXd> out) noexcept;
  void compute_indexes(const kinematics::Workspace& kin, double& w_b, double& w_r) noexcept;

  const task::TrackingProblem* problem_;
  control::Controller* controller_;
  Plant* plant_;
  double period_s_;
  int n_, m_;
  kinematics::Workspace kin_;
  std::vector<manipulability::ConstrainedJacobian> constrained_;
  control::ConstraintDrift drift_;  // at the true angles, for the log
  std::optional<control::RemoteCentreRows> rcm_rows_;
  manipulability::GramVolume tip_volume_;
  kinematics::Matrix6X tip_jacobian_;
  control::Command command_;
  control::OrientationReference orientation_;  // full pose: phi_d(t), held from the measured start like the controllers'
  Eigen::Vector3d rpy_d_, rpy_rate_;
  control::DistanceConstraints distances_;  // obstacles: the distances logged at true theta
  Eigen::VectorXd u_prev_, theta_meas_, theta_true_, theta_next_, velocity_, vd_work_;
  Eigen::Vector3d pd_, pd_dot_;
};

// Progress of a run: (rows done, rows total). Called once per row; keep it cheap.
using Progress = std::function<void(int, int)>;

// Runs the loop from theta0 for duration_s. When `stop` is given and becomes true, the loop ends after the
// step in progress (it is read between steps, never inside one) and returns the rows done, marked partial.
Log run(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant,
        const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s, const Progress& progress = {},
        const std::atomic<bool>* stop = nullptr);

// Builds a controller for a method; the default is control::make_controller (default_controller_factory()).
using ControllerFactory =
    std::function<std::unique_ptr<control::Controller>(const task::TrackingProblem&, const control::MethodSpec&)>;
ControllerFactory default_controller_factory();

// The plant of a scenario, for control period period_s (allocates; throws holotrack::Error on bad settings).
std::unique_ptr<Plant> make_plant(const io::PlantSpec& spec, const model::Robot& robot, double period_s);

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

}  // namespace holotrack::sim
