#pragma once
// The nonlinear program of the SQP method, the one program of every SQP block (control/sqp_control.hpp): N >= 1
// stages of the thesis' one-step problem (eqs 3.83-3.85), condensed into the commands U = [u_0; ...; u_N-1] (the
// angles theta_k+1 = theta + T (u_0 + ... + u_k) are eliminated, not kept as variables). With N = 1 (the default)
// it is eq 3.83-3.85 exactly, with no linear rows:
//   min  sum_k  f(theta_k+1, u_k)                       f: the weighted objective terms (SqpObjectiveWeights)
//               + w_s |u_k - u_k-1|^2                   (u_-1 = u_prev; the optional smoothing weight)
//   s.t. p_d(t + (k+1)T) - FK(theta_k+1) = r^(k+1) e               eq 3.84a at every stage (e = 0 unless the
//                                                                   tracking feedback is on: settings.hpp)
//        wrap(phi_d(t + (k+1)T) - RPY(theta_k+1)) = 0              full pose only (orientation_reference.hpp)
//        D Phi_cb J_b(theta_k+1) u_k,1..b = r_k                    eq 3.84b at every stage, every constraint
//        e_rcm(theta_k+1) = 0                                      the remote centre (remote_centre_rows.hpp)
//        velocity limits on every u_k; u_0 also in the one-period joint box and the trust box around u_prev
//        (the physical box wins where they do not meet, as in the one-step SQP)             bounds
//        |u_k - u_k-1| <= epsilon, theta^- + k m <= theta_k+1 <= theta^+ - k m   for k >= 1   linear rows
//        theta^- + N m <= theta_N + b u_N-1 <= theta^+ - N m  (N > 1)                  terminal braking rows
// The terminal rows keep the horizon recursively feasible: from u_N-1 the trust box brakes a joint within
// T u^2 / (2 epsilon) <= b |u|, and with b = max(T (v_max - epsilon) + m, T v_max / 2) / epsilon the plan shifted
// by one stage, its new last stage braking, meets them again (braking_coefficient_s). The margin
// m = 1e-6 + epsilon velocity_lag_s (settings.hpp) tightens stage k by k m, so the shifted plan meets the next
// period's rows with m to spare when the arm ends the period up to m off the prediction (a lagging velocity loop,
// rounding): without it a plan that brakes on the edge of its rows turns infeasible.
// The stage rows, in order: tracking (3, or 6 with the RPY rows), constraints, remote centre. Constraint feedback
// (constraint_feedback.hpp) is imposed where the SQP imposes the constraint, at the end of each period: r_k =
// v_d(t_k+1) without it (k_c = 0); with it, the reference of the constrained point keeps moving with v_d over the
// horizon and each stage feeds back the drift predicted at its start (ConstraintDrift::end_of_period_target):
//   r_k = (v_d(t_k+1) + k_c int_t_k^t_k+1 v_d + clip(k_c delta_k)) / (1 + k_c T),
//   delta_0 = the measured drift,  delta_k+1 = delta_k + int_t_k^t_k+1 v_d - T r_k
// (the drift of the plan once the stages before k meet their rows, so r_k is data and the rows' Jacobian is that
// of eq 3.84b; the planned drift decays by 1 / (1 + k_c T) per stage).
// The equality Jacobian is lower block-triangular: block (k, j <= k) is
// [-T J_v; -T E^-1 J_omega; T (dA/dq) u_k; T J_rcm] at theta_k+1 (+ [0; 0; A; 0] on the diagonal), i.e. one forward
// kinematics, Jacobian and index gradient per stage fill all of it; the objective gradient is a suffix sum over the
// stages. The rows are constant (built once).
// Which rows of the tip's Jacobian the objective sees (one rule at every N): eq 3.83's w_b and w_r, and -w of the tip
// without constraints, use the task's rows S (3 position rows, or 6 for a full pose), as KC and QP do; the named
// terms of SqpObjectiveWeights (tip_manipulability, relative_manipulability and the other indexes) are defined at
// the tip's position rows S = [I 0] whatever the task.
// Enforced obstacles (docs/obstacles.md) add the inequalities of the one-step SQP at every stage,
//   h_k,i = d_i(theta_k+1) - d_s >= 0        for every stage k and (body, obstacle) pair i,
// with block (k, j <= k) of their Jacobian T grad_theta d_i(theta_k+1) (DistanceConstraints), from the same forward
// kinematics as the stage's equalities; they too are lower block-triangular, in stage order.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "holotrack/control/constraint_feedback.hpp"
#include "holotrack/control/distance_constraints.hpp"
#include "holotrack/control/orientation_reference.hpp"
#include "holotrack/control/remote_centre_rows.hpp"
#include "holotrack/control/index_objectives.hpp"
#include "holotrack/control/settings.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/manipulability/gram_volume.hpp"
#include "holotrack/solvers/smooth_problem.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

// b of the terminal braking rows for one joint (s): the least that bounds the braking distance and keeps the
// shifted plan within the rows with margin_rad to spare (horizon_problem.cpp).
double braking_coefficient_s(double period_s, double velocity_max_radps, double epsilon_radps, double margin_rad);

class HorizonProblem final : public solvers::SmoothProblem {
 public:
  // problem must outlive this object.
  HorizonProblem(const task::TrackingProblem& problem, const SqpSettings& settings);

  int stages() const { return N_; }
  int dof() const { return n_; }
  int variables() const override { return N_ * n_; }
  int stage_equalities() const { return rows_track_ + rows_constraints_ + rows_rcm_; }
  int tracking_rows() const { return rows_track_; }  // 3, or 6 with the full pose
  int equalities() const override { return N_ * stage_equalities(); }
  // Trust rows (k = 1..N-1), joint-limit rows (k = 1..N-1), then the terminal braking rows (N > 1 only).
  int rows() const { return N_ > 1 ? (2 * N_ - 1) * n_ : 0; }
  int trust_rows() const { return (N_ - 1) * n_; }
  // Distance inequalities h >= 0 (header): pairs per stage, N times that in all (0 without enforced obstacles).
  int inequalities() const override { return N_ * distances_.pairs(); }

  // Fixes theta, t and u_prev; writes the bounds on U (variables()) and the sides of the rows (row_lower/upper()).
  // Stage 0's bounds are eqs 3.84c-d and the trust box |u_0 - u_prev| <= epsilon; where they do not meet, the
  // physical box wins and u_0 is held at its point nearest the trust box.
  void set_step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                const Eigen::Ref<const Eigen::VectorXd>& u_prev, Eigen::Ref<Eigen::VectorXd> lower,
                Eigen::Ref<Eigen::VectorXd> upper);
  // The same for a plan that starts at theta, predicted from the measured angles (latency compensation,
  // sqp_control.hpp): stage 0 also keeps to the command guard's one-period box at measured_theta
  // (control::command_box), so the guard never clips a command the solver chose; where that box and stage 0's do
  // not meet, the guard's wins, as the physical box does over the trust box.
  void set_step(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& measured_theta,
                double t_s, const Eigen::Ref<const Eigen::VectorXd>& u_prev, Eigen::Ref<Eigen::VectorXd> lower,
                Eigen::Ref<Eigen::VectorXd> upper);
  // The constant row matrix (rows() x variables()): u_k - u_k-1 and T (u_0 + ... + u_k), k = 1..N-1, then the
  // terminal braking rows; the trust rows may be dropped (SmoothProblem::linear_rows).
  const Eigen::MatrixXd& row_matrix() const { return rows_; }
  const Eigen::VectorXd& row_lower() const { return row_lower_; }
  const Eigen::VectorXd& row_upper() const { return row_upper_; }
  solvers::LinearRows linear_rows() const override { return {&rows_, &row_lower_, &row_upper_, trust_rows()}; }
  // The exact (constant) Hessian of the quadratic terms: 2 w_v I + 2 w_s D'D (variables() square).
  const Eigen::MatrixXd& quadratic_hessian() const { return quadratic_hessian_; }
  void add_constant_hessian(Eigen::Ref<Eigen::MatrixXd> B) const override { B += quadratic_hessian_; }
  // Stage k's terms depend on U through theta_k+1 = theta + T v_k and u_k (solvers::StageStructure).
  solvers::StageStructure stage_structure() const override { return {N_, n_, stage_equalities(), distances_.pairs()}; }
  // T df_k/dtheta_k+1 of the non-quadratic objective terms (f's u_k terms are the quadratic |u_k|^2).
  void stage_objective_gradients(Eigen::Ref<Eigen::MatrixXd> G) const override { G = angle_grad_; }

  // F(U); fills grad (variables()), c (equalities()) and the Jacobian (equalities() x variables()). No allocation.
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& U, Eigen::Ref<Eigen::VectorXd> grad,
                  Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  // The same, and the distance inequalities h (inequalities(), stage-major: h[k * pairs + i]) with their Jacobian
  // (inequalities() x variables()) from the same stage kinematics. No allocation.
  double evaluate_all(const Eigen::Ref<const Eigen::VectorXd>& U, Eigen::Ref<Eigen::VectorXd> grad,
                      Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian,
                      Eigen::Ref<Eigen::VectorXd> h, Eigen::Ref<Eigen::MatrixXd> h_jacobian) override;
  void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& U, Eigen::Ref<Eigen::VectorXd> h,
                             Eigen::Ref<Eigen::MatrixXd> h_jacobian) override;
  // A new run: the drift reference restarts and a held orientation is latched again at the next set_step.
  void reset() {
    drift_.reset();
    orientation_.reset();
  }
  // Residuals of the first stage at u_0 (the command applied): |tracking|_inf (m, and rad for the RPY rows) and
  // |constraint|_inf (with the remote centre's rows, m).
  void first_stage_residuals(const Eigen::Ref<const Eigen::VectorXd>& u0, double& tracking_m, double& constraint);

  // The stage objective f(theta_next, u) without the smoothing term and its gradients in theta_next and u
  // (exposed for the finite-difference tests). No allocation.
  double stage_objective(const Eigen::Ref<const Eigen::VectorXd>& theta_next,
                         const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> grad_theta,
                         Eigen::Ref<Eigen::VectorXd> grad_u);

 private:
  // Kinematics at theta_next into ws_ and constrained_ (with index gradients when the objective needs them); the
  // tip's Jacobian there into *tip_J_at_ (the first constraint's when it has computed it).
  void stage_kinematics(const Eigen::Ref<const Eigen::VectorXd>& theta_next, bool gradients);
  double objective_terms(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> grad_theta,
                         Eigen::Ref<Eigen::VectorXd> grad_u);

  const task::TrackingProblem& problem_;
  SqpSettings settings_;
  int N_, n_, rows_track_, rows_constraints_, rows_rcm_;
  double period_s_, k_c_;
  double error_ratio_;     // r = 1 - k_e T of the tracking feedback (0: the thesis' law, settings.hpp)
  double chain_length_m_;  // l_w of the relative index
  kinematics::Workspace ws_;
  std::vector<manipulability::ConstrainedJacobian> constrained_;
  manipulability::GramVolume tip_volume_;     // the position rows (named terms; eq 3.83's without constraints when 3)
  manipulability::GramVolume thesis_volume_;  // the task's 6 rows: eq 3.83's -w of the tip for a full pose
  kinematics::Matrix6X tip_J_;
  const kinematics::Matrix6X* tip_J_at_ = nullptr;
  IndexObjectives index_objectives_;  // the manipulability-index terms (index_objectives.hpp)
  Eigen::MatrixXd rows_, quadratic_hessian_;
  Eigen::MatrixXd pd_m_;    // 3 x N: p_d(t + (k+1)T)
  Eigen::MatrixXd vd_;      // rows_constraints x N: r_k
  Eigen::Matrix3Xd rpy_d_;  // 3 x N: phi_d(t + (k+1)T) (full pose)
  ConstraintDrift drift_;
  OrientationReference orientation_;
  std::optional<RemoteCentreRows> rcm_rows_;
  kinematics::Matrix6X analytic_J_;
  Eigen::VectorXd vd_integral_, drift_ahead_;
  Eigen::MatrixXd angle_grad_;  // n x N: T df_k/dtheta_k+1
  Eigen::VectorXd theta_, u_prev_, theta_next_, grad_theta_, grad_u_, suffix_, residual_, work_n_;
  Eigen::VectorXd guard_lower_, guard_upper_;  // the command guard's box at the measured angles
  Eigen::MatrixXd stage_block_, rows_derivative_;
  DistanceConstraints distances_;  // the enforced (body, obstacle) pairs, none without enforced obstacles
  Eigen::VectorXd row_lower_, row_upper_;
  Eigen::VectorXd no_h_;  // size 0: evaluate() without the inequalities
  Eigen::MatrixXd no_h_jacobian_;
  Eigen::VectorXd scratch_grad_, scratch_c_;  // evaluate_inequalities() alone
  Eigen::MatrixXd scratch_jacobian_;
};

}  // namespace holotrack::control
