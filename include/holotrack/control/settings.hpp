#pragma once
// Settings of the three methods: plain structs, one-to-one with the scenario's method keys
// (docs/scenario.md), with documented defaults and validate() (throws holotrack::Error).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace holotrack::control {

enum class VelocityLimitMode { Clamp, Scale };        // KC: clip each joint (thesis), or scale u uniformly
enum class WbPushMode { JointSpace, TaskNullSpace };  // KC: eq 3.13 as printed, or through the task null space
enum class KcGradients { Exact, ThesisFit };          // KC: exact grad w_b, w_r, or of the thesis' fits (eqs 4.11-4.12)
enum class QpDerivatives { FiniteDifference, Exact };  // QP: eqs 3.25-3.26 with delta, or analytic
// SQP backend: holotrack's solver; NLopt's SLSQP (Kraft's code) to the block's tolerance; or the same SLSQP stopped as
// the thesis ran it, pyOpt's SLSQP at its defaults (ACC = 1e-6 on the objective change and the constraints, MAXIT = 50)
// with no second solve where it stops infeasible (docs/methods.md, "The thesis' solver, as run").
enum class SqpBackend { Own, NloptSlsqp, PyoptSlsqp };

// Kinematic control (thesis 3.1, Algorithm 2).
struct KcSettings {
  Eigen::VectorXd kp_per_s = Eigen::Vector3d(2.5, 3.0, 3.75);  // diag K_p (eq 2.33), 3 or 6 entries
  double k_b = 0.0;                                            // eq 3.15 gain on grad w_b
  double k_r = 0.0;                                            // eq 3.16 gain on grad w_r
  WbPushMode wb_push = WbPushMode::JointSpace;
  // The gradients eqs 3.15-3.16 climb: exact, or those of the thesis' curve fits on Baxter (eqs 4.11-4.12 with
  // Table 4.5, manipulability/thesis_fits.hpp), as the thesis computed them; the fits hold for its arm and constraint.
  KcGradients gradients = KcGradients::Exact;
  double k_joint_limits = 0.0;  // K_0 on grad beta(theta), Table 3.4
  VelocityLimitMode velocity_limits = VelocityLimitMode::Clamp;
  double pinv_tolerance = 1e-9;  // singular values below tol * sigma_max are dropped
  void validate(int task_rows, const std::string& source, const std::string& key) const;
};

// Quadratic programming (thesis 3.2, eqs 3.27-3.28, Algorithm 3).
struct QpSettings {
  double k1_per_s = 6.0;  // eq 3.28a
  double alpha_b = 0.0;   // eq 3.27 weights
  double alpha_r = 0.0;
  QpDerivatives derivatives = QpDerivatives::FiniteDifference;
  double fd_delta_rad = 0.01;    // delta of eqs 3.25-3.26
  double regularization = 1e-6;  // minimum eigenvalue of the convexified QP Hessian
  // Not in the thesis: w_v |u|^2 added to eq 3.27's objective (its rate form, docs/methods.md), per (rad/s)^2. It
  // gives the directions of negative curvature a finite minimiser inside the box, so u stops riding the limits.
  double velocity_weight = 0.0;
  void validate(const std::string& source, const std::string& key) const;
};

// Weights of the SQP objective, a weighted sum of terms evaluated at the end of each period
// (docs/methods.md, "SQP objectives"). The default is the thesis' eq 3.83 alone.
struct SqpObjectiveWeights {
  double thesis = 1.0;                   // (1 - alpha)(-w_b) + alpha (-w_r), or -w of the tip without constraints
  double tip_manipulability = 0.0;       // -w(S J_e), the tip's Yoshikawa index (eq 2.49)
  double joint_limit_distance = 0.0;     // -beta(theta), the joint-limit potential of Table 3.4
  double velocity_norm = 0.0;            // |u|^2 (rad/s)^2: the minimum joint-velocity norm
  double relative_manipulability = 0.0;  // -w_n = -det(S J_e S J_e')^(1/3) / l_w^2, the relative index of the tip
  // The other indexes of thesis 2.6 at the tip's position rows S J_e (manipulability/index_gradients.hpp):
  double min_semi_axis = 0.0;              // -sigma_min(S J_e) (m/rad), the velocity ellipsoid's smallest semi-axis
  double inverse_condition = 0.0;          // -sigma_min / sigma_max of S J_e, in [0, 1]
  double polytope_volume = 0.0;            // -vol (m/s)^3 of the velocity polytope (zonotope, eqs 2.52-2.54)
  double extended_manipulability = 0.0;    // -w_em (eq 2.66), the conservative joint-limit penalties
  double null_space_manipulability = 0.0;  // -w_rm (eq 2.67) for failed_joints
  double avoidance = 0.0;                  // -||J_A (I - J_e^+ J_e)||_F^2 (m/rad)^2 (eq 2.60) at the avoidance point
  std::vector<int> failed_joints{};        // joint indices 0..n-1 of w_rm (distinct, at least one)
  std::string avoidance_link{};            // the link of the avoidance point J_A
  Eigen::Vector3d avoidance_offset_m = Eigen::Vector3d::Zero();  // its offset in that link's frame
  bool has_index_terms() const {
    return min_semi_axis != 0.0 || inverse_condition != 0.0 || polytope_volume != 0.0 ||
           extended_manipulability != 0.0 || null_space_manipulability != 0.0 || avoidance != 0.0;
  }
  bool is_thesis() const {
    return thesis == 1.0 && tip_manipulability == 0.0 && joint_limit_distance == 0.0 && velocity_norm == 0.0 &&
           relative_manipulability == 0.0 && !has_index_terms();
  }
};

// The largest SQP program (N x dof variables) whose steps are sure to allocate nothing with the own backend: Eigen
// packs a product's blocks on the stack up to EIGEN_STACK_ALLOCATION_LIMIT (2 MiB, CMakeLists.txt), and a product of
// two n x n matrices packs up to n^2 doubles, which fit up to n = 512 (tests/control/allocation_test.cpp runs 506).
// Past it the scenario reader warns.
inline constexpr int kAllocationFreeVariables = 512;
static_assert(EIGEN_STACK_ALLOCATION_LIMIT >= 8 * kAllocationFreeVariables * kAllocationFreeVariables);

// Sequential quadratic programming (thesis 3.3.5, eqs 3.79-3.85, Algorithm 13).
struct SqpSettings {
  double alpha = 0.5;          // eq 3.83: (1 - alpha)(-w_b) + alpha (-w_r)
  double epsilon_radps = 0.5;  // trust box |u - u_prev| <= epsilon (the thesis gives no value)
  double tolerance = 1e-10;    // KKT / equality tolerance
  int max_iterations = 100;
  double time_budget_us = 0.0;    // 0: none
  double smoothing_weight = 0.0;  // optional w_s |u - u_prev|^2 (0 = faithful to eq 3.83)
  SqpBackend backend = SqpBackend::Own;
  int horizon = 1;              // N periods planned ahead (receding horizon, first command applied); 1 = eq 3.83
  double horizon_metric = 1.0;  // mu of the SQP's starting Hessian mu I (+ the exact quadratic terms), every N
  // The arm acts latency_s after the angles were read (messaging, the solve): plan from theta + latency_s u_prev at
  // t + latency_s, where the command will start to act (0: plan from the angles as read, the thesis' law).
  double latency_s = 0.0;
  // How long the arm's joint velocity lags the command beyond what the plan models (its velocity loop, unmodelled
  // delay). A plan that brakes at the trust box's full rate rides the edge of its joint-limit rows, and an arm that
  // lags ends each period beyond the plan's prediction by up to epsilon lag; the planned stage k (N > 1) keeps
  // k (1e-6 rad + epsilon lag) inside the joint limits, so the shifted plan stays feasible.
  double velocity_lag_s = 0.03;
  // k_e of the tip's measured error e = p_d(t) - FK(theta): the plan asks e r^(k+1) at stage k, r = 1 - k_e T, instead
  // of 0 at every stage (0: off, the thesis' law, which corrects the whole measured error, encoder steps included, in
  // one period). In (0, 1 / T].
  double tracking_gain_per_s = 0.0;
  // The own solver's model of the Hessian for N > 1: stage by stage (solvers::StagewiseHessian) or one dense BFGS
  // matrix. Not a scenario key: the dense model stays for the benchmarks' comparison (bench/horizon_bench.cpp).
  bool stagewise_hessian = true;
  SqpObjectiveWeights objective;
  void validate(const std::string& source, const std::string& key) const;
};

}  // namespace holotrack::control
