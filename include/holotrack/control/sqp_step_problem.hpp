#pragma once
// The nonlinear program of one SQP control step (thesis eqs 3.79-3.85), in the command u:
//   min  (1 - alpha)(-w_b(theta + uT)) + alpha(-w_r(theta + uT)) [+ w_s |u - u_prev|^2]      (3.83)
//   s.t. p_d(t + T) - FK(theta + uT) = 0                                                        (3.84a)
//        wrap(phi_d(t + T) - RPY(theta + uT)) = 0   full pose only (eq 2.8; d/du = -T E^-1 J_omega)
//        d_k(theta + uT) - d_s >= 0   every (body, obstacle) pair, with obstacles (d/du = T G_k(theta + uT), both backends)
//        D Phi_cb J_b(theta + uT) u_1..b = v_d(t + T)   for every constraint                    (3.84b)
//        lower <= u <= upper  (velocity limits, one-period joint-limit box, trust box, 3.84c-d)
//        e_rcm(theta + uT) = 0                          the remote centre, 2 rows (remote_centre_rows.hpp)
// Constraint feedback (constraint_feedback.hpp) is imposed where SQP imposes the constraint, at the end of the
// period: D V_c(theta + uT) = v_d(t + T) + k_c drift(t + T), with the drift at t + T predicted to first order from
// the one measured at theta, drift + int_t^{t+T} v_d - T D V_c; solved for D V_c this is the target
//   (v_d(t + T) + k_c (drift + int_t^{t+T} v_d)) / (1 + k_c T)
// on the right of eq 3.84b (k_c = 0: eq 3.84b as printed).
// Both indexes are evaluated at the whole theta + uT (w_r depends on theta_2..b through the
// constraint too). Without constraints the objective is -w of the tip (Table 3.4); the indexes use the task's
// rows S (position-only: 3, full pose: 6), as in KC and QP.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "holotrack/control/constraint_feedback.hpp"
#include "holotrack/control/remote_centre_rows.hpp"
#include "holotrack/control/distance_constraints.hpp"
#include "holotrack/control/orientation_reference.hpp"
#include "holotrack/control/settings.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/manipulability/gram_volume.hpp"
#include "holotrack/solvers/smooth_problem.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

class SqpStepProblem final : public solvers::SmoothProblem {
 public:
  SqpStepProblem(const task::TrackingProblem& problem, const SqpSettings& settings);

  // Fixes theta, t and u_prev for the next evaluations, and writes the bounds on u (eq 3.84c-d and the
  // trust box |u - u_prev| <= epsilon; where they do not meet, the physical box wins and u is held at
  // its point nearest the trust box).
  void set_step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, const Eigen::Ref<const Eigen::VectorXd>& u_prev,
                Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper);

  int variables() const override { return n_; }
  int equalities() const override { return rows_track_ + rows_constraints_ + rows_rcm_; }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> grad,
                  Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) override;

  int inequalities() const override { return distances_.pairs(); }
  void evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> h,
                             Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  // A new run: the drift reference restarts, and the held orientation (full pose without
  // problem.orientation_rpy) is forgotten, so the next set_step latches it.
  void reset() {
    drift_.reset();
    orientation_.reset();
  }
  // Residuals at u without derivatives: |tracking|_inf (m, and rad for the RPY rows) and |constraint|_inf at the
  // end of the period.
  void residuals(const Eigen::Ref<const Eigen::VectorXd>& u, double& tracking_m, double& constraint);
  int tracking_rows() const { return rows_track_; }

 private:
  const task::TrackingProblem& problem_;
  SqpSettings settings_;
  int n_, rows_track_, rows_constraints_, rows_rcm_;
  double k_c_;
  kinematics::Workspace ws_;
  ConstraintDrift drift_;
  std::optional<RemoteCentreRows> rcm_rows_;
  std::vector<manipulability::ConstrainedJacobian> constrained_;
  manipulability::GramVolume tip_volume_;
  kinematics::Matrix6X tip_J_;
  Eigen::VectorXd theta_, u_prev_, theta_next_, vd_, vd_integral_, residual_;
  Eigen::MatrixXd rows_derivative_;  // (dA/dq_j) u_1..b of one constraint, m x n
  Eigen::Vector3d pd_next_m_;
  OrientationReference orientation_;
  Eigen::Vector3d rpy_d_next_rad_ = Eigen::Vector3d::Zero(), rpy_rate_work_ = Eigen::Vector3d::Zero();
  kinematics::Matrix6X analytic_J_;  // blkdiag(I, E^-1) J of the tip at theta + uT (eq 2.29)
  DistanceConstraints distances_;    // enforced obstacles only
  double period_s_;
};

}  // namespace holotrack::control
