#pragma once
// Kinematic control, KC (thesis 3.1, Algorithm 2; eqs 2.33-2.34, 3.1-3.16; Table 3.4 for the limits).
//
// Per step at theta, t: e_p = p_d(t) - p_e, u_p = K_p e_p + p_d'(t) (eq 2.33; 3 rows, or 6 with RPY and the
// analytic Jacobian of eq 2.29, see tip_task.hpp).
//  * No constraint:  u = J_Ae^+ u_p + (I - J_Ae^+ J_Ae) phi                                        (eq 2.34, Table 3.4)
//                    phi = K_0 (dbeta/dtheta)^T + k_r (dw/dtheta)^T, w = w(S J_e) (w_r with m = 0; k_b unused).
//  * Constraints on one link b (several on the same link are stacked into one D, all expressed at the first
//    one's point F_c through the constant twist map between the points), with A, Z, J_r of
//    manipulability::ConstrainedJacobian (A = D Phi_cb J_b, Z an orthonormal basis of null(A)):
//      [u_f; u_b+1..n] = J_r^+ (V_p - J_e1 A^+ v_d) + (I - J_r^+ J_r) mu_r                        (eq 3.12)
//      u_1..b         = Z u_f + A^+ v_d [+ (I - J_b^+ J_b) mu_b when wb_push = JointSpace]          (eqs 3.13-3.14)
//      mu_b = k_b (dw_b/dtheta_1..b)^T                                                             (eq 3.15)
//      mu_r = blkdiag(Z, I)^T (k_r grad w_r [+ k_b grad w_b when TaskNullSpace] + K_0 grad beta)   (eq 3.16)
//    V_p = [u_p position rows; E(phi) u_p RPY rows] (the geometric rows of J_r), and J_b = S J_b of w_b.
//    The term -J_e1 A^+ v_d is not in eq 3.12: without it a rheonomic v_d moves the tip by J_e1 A^+ v_d;
//    with it J_Ae u = u_p holds exactly (it is 0 for scleronomic constraints, so the thesis is unchanged there).
//    blkdiag(Z, I)^T maps a joint-space gradient into the reduced coordinates [u_f; u_b+1..n] (chain rule).
//    JointSpace is eq 3.13 as printed: it keeps F_b's origin still but can disturb the tip and the constraint
//    (it vanishes in the thesis' Baxter setting, where null(S J_b) = e_b and dw_b/dtheta_b = 0); TaskNullSpace
//    climbs w_b through the task null space and keeps both equalities.
// Velocity limits (Table 3.4): Clamp clips each joint to +-v_max (the thesis); Scale divides u by
// max(1, max_i |u_i| / v_max_i), keeping its direction. Then control::guard_command (one-period joint-limit box). J^+
// is control::Pseudoinverse (damped near singularities, see pseudoinverse.hpp). Constraint feedback
// (constraint_feedback.hpp): v_d is replaced by v_d(t) + k_c drift(theta), the drift measured at the start of the
// period, where KC imposes the constraint. Remote centre (remote_centre_rows.hpp) on its own, without holonomic
// constraints: A = J_rcm over all n joints (b = n), v = -k_c e, solved by VelocityConstrainedTask; k_b and k_r must be
// 0 (w_b and w_r of that constraint are not derived), K_0 is kept. StepInfo: tracking_residual_m = |J_Ae u - u_p|,
// constraint_residual = |A u_1..b - v_d| at the returned u; status Solved, or Fallback (u = 0, then guarded) when
// theta, t or the computed u is not finite.
#include <Eigen/Core>
#include <memory>
#include <optional>

#include "holotrack/control/constraint_feedback.hpp"
#include "holotrack/control/controller.hpp"
#include "holotrack/control/manipulability_model.hpp"
#include "holotrack/control/pseudoinverse.hpp"
#include "holotrack/control/remote_centre_rows.hpp"
#include "holotrack/control/settings.hpp"
#include "holotrack/control/tip_task.hpp"
#include "holotrack/control/velocity_constrained_task.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/constrained.hpp"

namespace holotrack::control {

class KinematicControl final : public Controller {
 public:
  // Validates the problem and the settings; throws holotrack::Error for invalid ones and when the constraints sit
  // on more than one link ("KC supports constraints on one link only; use qp or sqp") or, stacked, are dependent,
  // and for a remote centre together with holonomic constraints or with k_b, k_r != 0.
  KinematicControl(const task::TrackingProblem& problem, const KcSettings& settings);
  // The problem-side rules above, without building anything (for scenario checks): the first one broken, with the
  // path of what KC cannot take (constraints[i], remote_centre, obstacles; gradients: the setting); nullopt: none.
  static std::optional<task::RuleProblem> support_problem(const task::TrackingProblem& problem,
                                                          const KcSettings& settings);
  // Throws holotrack::Error keyed by problem.key_of (relative to the task: "constraints.<name>", "remote_centre").
  static void check_supported(const task::TrackingProblem& problem, const KcSettings& settings);

  std::string name() const override { return "kc"; }
  void step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, const Eigen::Ref<const Eigen::VectorXd>& u_prev,
            Command& command) noexcept override;
  void reset() noexcept override;  // forgets the held orientation (6-row tasks)

  // Of the last step: the velocity-limit stage (Clamp or Scale) changed u; u_p; the pseudo-inverse of
  // J_Ae (no constraint) or J_r (constrained) and its damping.
  bool velocity_limited() const { return velocity_limited_; }
  const Eigen::VectorXd& task_velocity() const { return u_p_; }
  const Pseudoinverse& task_pseudoinverse() const {
    return rcm_ ? rcm_task_->task_pseudoinverse() : constrained_ ? pinv_r_ : pinv_e_;
  }
  const KcSettings& settings() const { return settings_; }

 private:
  void unconstrained_command(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, Eigen::Ref<Eigen::VectorXd> u);
  void constrained_command(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, Eigen::Ref<Eigen::VectorXd> u);
  void remote_centre_command(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, Eigen::Ref<Eigen::VectorXd> u);
  void limit_velocity(const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> u);

  task::TrackingProblem problem_;
  KcSettings settings_;
  task::HolonomicConstraint stacked_;  // the constraints of link b as one, at the first one's point (0 rows: none)
  int n_, k_, b_, m_;
  bool constrained_;
  bool rcm_;
  double k_c_;  // constraint feedback gain (1/s)
  ConstraintDrift drift_;
  std::optional<RemoteCentreRows> rcm_rows_;
  std::optional<VelocityConstrainedTask> rcm_task_;
  Eigen::VectorXd rcm_target_;
  kinematics::Workspace kin_;
  kinematics::Matrix6X Je_;
  TipTask tip_task_;
  TipVolume tip_volume_;                                   // no constraint, k_r != 0
  std::optional<manipulability::ConstrainedJacobian> cj_;  // constrained
  Pseudoinverse pinv_e_, pinv_r_, pinv_b_, pinv_a_;        // of J_Ae, J_r, S J_b, A
  model::PointOnLink frame_b_origin_;
  kinematics::Matrix6X Jb_;
  Eigen::VectorXd u_p_, v_p_, vd_, x0_, rhs_, uc_, mu_r_, mu_b_;
  Eigen::VectorXd fit_grad_w_b_, fit_grad_w_r_;  // gradients: thesis_fit (eqs 4.11-4.12)
  Eigen::VectorXd grad_beta_, work_n_, work_b_, work_k_, work_m_;
  bool velocity_limited_ = false;
};

}  // namespace holotrack::control
