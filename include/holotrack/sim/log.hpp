#pragma once
// A run's log: the whole run in memory (Log, struct of arrays), one row of it (LogRow, what ClosedLoop::step
// makes), and what it holds besides its rows (LogHeader: what ran, the columns' sizes).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "holotrack/control/step_status.hpp"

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
  bool partial = false;  // stopped before its last row (keep_rows); every kept row is complete
};

// Keeps the first `rows` rows of every column (0 < rows <= log.rows()) and marks the log partial
// (src/sim/partial_log.cpp). Allocates: called once, after a stop request.
void keep_rows(Log& log, int rows);

// Rows of a run: floor(duration / T + 1e-9) + 1 (t = 0 and t = duration both logged when T divides it); 1 for a
// period <= 0 or a duration < 0 or not finite. row_count saturates at INT_MAX (a run refuses more: log_header).
std::int64_t row_count_wide(double duration_s, double period_s);
int row_count(double duration_s, double period_s);

// What ran and the sizes of a log's columns: a Log without its rows, enough to write log.csv's header.
struct LogHeader {
  std::string label, controller, plant;  // as in Log
  double period_s = 0.0;
  std::vector<std::string> joint_names;
  Eigen::VectorXd velocity_max;
  int dof = 0, constraint_rows = 0;
  bool remote_centre = false, orientation = false;
  std::vector<std::string> distance_names;
  double min_distance_m = 0.0;
  int rows = 0;  // rows the run will make (row_count); fewer when it is stopped
};
LogHeader header_of(const Log& log);
// A log of header.rows zero rows with the header's metadata (allocates).
Log make_log(const LogHeader& header);

// One row of a log: the Log's columns at one k, with the same names and units (sized once from a header).
struct LogRow {
  explicit LogRow(const LogHeader& header);
  double t_s = 0.0;
  Eigen::Vector3d pd_m, pe_m, pm_m, e_m, d_m;
  Eigen::VectorXd vc, vc_end, vc_plant, vd, drift;  // m each
  double rcm_error_m = 0.0;                         // read only with a remote centre
  double w_b = 0.0, w_r = 0.0;
  Eigen::VectorXd theta_rad, theta_meas_rad, u_radps;  // n each
  control::StepStatus status = control::StepStatus::Solved;
  int iterations = 0;
  double solve_us = 0.0, tracking_residual_m = 0.0, constraint_residual = 0.0;
  bool guard_clipped = false;
  double min_joint_margin_rad = 0.0;
  Eigen::Vector3d rpy_d_rad, rpy_e_rad, e_rpy_rad;  // read only for a full pose
  double angle_error_rad = 0.0;
  Eigen::VectorXd distance_m;  // one per obstacle pair
};

// Row k of a log into `row` / `row` into column k of a log (both sized alike; no allocation).
void read_row(const Log& log, int k, LogRow& row) noexcept;
void write_row(const LogRow& row, Log& log, int k) noexcept;

}  // namespace holotrack::sim
