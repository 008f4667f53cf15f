#pragma once
// Performance indexes of a closed-loop run (thesis 4.2-4.6): integrals by the trapezoidal rule over the
// logged samples t_0 .. t_N, per axis of e = p_d - p_e (m, s).
//   ISE  = int e^2 dt        (eq 4.2, m^2 s)      IAE  = int |e| dt      (eq 4.3, m s)
//   ITAE = int t |e| dt      (eq 4.4, m s^2)      ITSE = int t e^2 dt    (eq 4.5 with the t its name and
//                                                  Tables 4.4-4.11 imply; the printed 4.5 omits it, m^2 s^2)
//   l2   = sqrt(sum_k e_k^2) (eq 4.6 over the samples of one axis, m: Table 4.4 gives l2^2 = ISE / T)
//   W_b  = int w_b dt, W_r = int w_r dt (eqs 4.13-4.14)
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "holotrack/control/step_status.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::analysis {

// Order statistics of the per-step solve time (us): median (mean of the two middle samples for an even
// count), p99 = the nearest-rank 99th percentile (the ceil(0.99 N)-th smallest), max.
struct SolveTimeStats {
  double median_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

// Constraint velocity error v_c - v_d over every constraint row and log row (m/s or rad/s).
struct ConstraintError {
  double max_abs = 0.0;  // max |v_c - v_d|
  double rms = 0.0;      // sqrt(mean (v_c - v_d)^2), mean over rows x constraint rows (0 without constraints)
};

// Full pose: the same integrals per RPY axis of the wrapped error e_o = wrap(phi_d - phi) (rad, s), and the
// rotation angle between the desired and the actual orientation (free of the RPY singularity).
struct OrientationMetrics {
  bool present = false;                            // the run tracked the full pose
  Eigen::Vector3d ise = Eigen::Vector3d::Zero();   // rad^2 s
  Eigen::Vector3d iae = Eigen::Vector3d::Zero();   // rad s
  Eigen::Vector3d itae = Eigen::Vector3d::Zero();  // rad s^2
  Eigen::Vector3d itse = Eigen::Vector3d::Zero();  // rad^2 s^2
  Eigen::Vector3d l2 = Eigen::Vector3d::Zero();    // rad
  Eigen::Vector3d max_abs_error_axis_rad = Eigen::Vector3d::Zero();
  double max_angle_error_rad = 0.0;  // max_k angle(R_d, R)
  double iae_angle = 0.0;            // int angle dt (rad s)
};

// Distance constraints: the smallest signed distance of each (body, obstacle) pair over the run (m).
struct ObstacleMetrics {
  std::vector<std::string> names;      // the log's distance columns
  std::vector<double> min_distance_m;  // per pair
  double min_over_pairs_m = 0.0;       // min of the above (0 without obstacles)
  double required_m = 0.0;             // d_s the constraints keep
  int rows_below_required = 0;         // log rows where some pair is closer than d_s - 1e-4 m
};

struct Metrics {
  int rows = 0;
  double duration_s = 0.0;  // t_N - t_0
  Eigen::Vector3d ise = Eigen::Vector3d::Zero();
  Eigen::Vector3d iae = Eigen::Vector3d::Zero();
  Eigen::Vector3d itae = Eigen::Vector3d::Zero();
  Eigen::Vector3d itse = Eigen::Vector3d::Zero();
  Eigen::Vector3d l2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_abs_error_axis_m = Eigen::Vector3d::Zero();  // max_k |e_axis(t_k)|
  double max_abs_error_m = 0.0;                                    // max over axes of the above (infinity norm)
  double max_error_norm_m = 0.0;                                   // max_k |e(t_k)| (Euclidean)
  // max_k max_axis |e + d| = |p_d - FK(true theta)|: the error without the arm's accuracy offset d, which no
  // method can act on (the controller sees only theta) and which is the same in every run of a seed.
  double max_abs_error_without_offset_m = 0.0;
  double W_b = 0.0, W_r = 0.0;
  ConstraintError vc;        // algorithm level, A(theta) u (KC and QP meet eq 3.28b here)
  ConstraintError vc_end;    // end of period, A(theta + u T) u (SQP meets eq 3.84b here)
  ConstraintError vc_plant;  // the arm's mean constraint velocity over each period
  // Drift of the constraint points along D (sim::Log::drift, m or rad): max over rows and constraint rows of
  // |drift|, the largest |drift| of the last row, and sqrt(mean drift^2) over rows x constraint rows (0 without
  // constraints).
  double max_abs_drift = 0.0;
  double final_abs_drift = 0.0;
  double rms_drift = 0.0;
  // Remote centre: distance of the trocar from the shaft (sim::Log::rcm_error_m), max and RMS over the rows.
  double max_rcm_error_m = 0.0;
  double rms_rcm_error_m = 0.0;
  double min_joint_margin_rad = 0.0;  // min over the run of the distance to the nearest position limit
  double max_velocity_ratio = 0.0;    // max_k max_i |u_i| / v_max_i
  // The commands a real arm would receive: max_k max_i |u_i(k)| (rad/s, m/s for a prismatic joint), and their
  // smoothness sqrt(mean_k>=1 |u(k) - u(k-1)|^2), |.| Euclidean over the joints (rad/s; 0 for fewer than 2 rows).
  double max_abs_command_radps = 0.0;
  double rms_command_change_radps = 0.0;
  SolveTimeStats solve_us;
  std::array<int, control::step_status_count> status_counts{};  // indexed by StepStatus
  int guard_clipped_steps = 0;
  int iterations_max = 0;
  OrientationMetrics orientation;
  ObstacleMetrics obstacles;

  int count(control::StepStatus status) const { return status_counts[static_cast<std::size_t>(status)]; }
};

// Every metric of the log's rows, through analysis::MetricsSink (running_metrics.hpp): the same bits as a run
// streamed into one.
Metrics compute_metrics(const sim::Log& log);

// int f dt by the trapezoidal rule over samples (t_k, f_k); 0 for fewer than 2 samples.
double trapezoid(const Eigen::Ref<const Eigen::VectorXd>& t, const Eigen::Ref<const Eigen::VectorXd>& f);

// Eqs 4.2-4.6 and the maximum of |e| for each row (axis) of an error signal sampled at t, in the signal's unit.
struct AxisIntegrals {
  Eigen::Vector3d ise, iae, itae, itse, l2, max_abs;
};
AxisIntegrals axis_integrals(const Eigen::VectorXd& t, const Eigen::Matrix3Xd& errors);
SolveTimeStats solve_time_stats(const Eigen::Ref<const Eigen::VectorXd>& solve_us);

}  // namespace holotrack::analysis
