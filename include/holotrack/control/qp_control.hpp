#pragma once
// Quadratic programming, QP (thesis 3.2, eqs 3.27-3.28, Algorithm 3). Per step at theta, t, over u (n joints):
//
//   minimise   1/2 u' H u + g' u
//   subject to J_Ae u = p_d'(t) + k_1 e_p                                 (eq 3.28a; 3 rows, or 6 with RPY)
//              D_c Phi_cb J_b u_1..b = v_d,c(t)   for every constraint c   (eq 3.28b; A of ConstrainedJacobian)
//              lower <= u <= upper                 (control::command_box: eqs 3.28c-d, 3.28c linearised over T)
//              d_k' = G_k u >= -xi (d_k - d_s) / (d_i - d_s)   every (body, obstacle) pair with d_k < d_i
//                                                  (velocity damper, control::DistanceConstraints;
//                                                   kept in the elastic problem)
//
// Objective (eq 3.27): the quadratic model of W = alpha_b w_b + alpha_r w_r (control::ManipulabilityModel) along
// the motion of one period, theta + u T:  W(theta + u T) ~ W + T grad' u + T^2/2 u' H_W u. Eq 3.22 prints
// grad' u + 1/2 u' H_W u, i.e. it takes u for the displacement; the chain rule puts T on the gradient and T^2
// on the Hessian. Dividing by T (which leaves the minimiser unchanged) gives the mean rate of W over the period:
//   g = -grad W,   H_model = -T H_W       (the literal eq 3.22 weighs the curvature 1/T times too much).
// Convexification: -T H_W is indefinite in general (W is maximised); its eigen-decomposition V diag(l) V' is
// replaced by V diag(max(l, regularization)) V' (the nearest matrix, in the Frobenius norm, with eigenvalues
// >= regularization). With alpha_b = alpha_r = 0, H = regularization I: the minimum-norm velocity QP.
// Velocity cost (not in the thesis; QpSettings::velocity_weight w_v): + w_v |u|^2, i.e. H += 2 w_v I after the
// convexification, so that the directions of negative curvature have a minimiser inside the box.
// Solved by solvers::DenseQp (Goldfarb-Idnani, warm-started from the previous step's active set).
// Infeasible equalities (e.g. the tracking velocity is out of reach inside the bounds): the elastic problem
//   minimise 1/2 u' H u + g' u + rho/2 |E u - e|^2  subject to the bounds only  (rho = elastic_weight)
// is solved and returned with status Infeasible. MaxIterations returns the last iterate (guarded);
// a non-finite theta or t, or a solver failure, returns Fallback with u = 0 (guarded).
// StepInfo: iterations of the solver(s); tracking_residual_m = |J_Ae u - (p_d' + k_1 e_p)| and
// constraint_residual = |A u_1..b - v_d| (all constraints) at the returned u.
// Constraint feedback (constraint_feedback.hpp): v_d,c(t) + k_c drift_c(theta) on the right of eq 3.28b, the drift
// measured at the start of the period, where the QP imposes the constraint. A remote centre adds the 2 rows
// J_rcm(theta) u = -k_c e(theta) (remote_centre_rows.hpp: its linearisation with the feedback gain).
// At most max_dof joints (the eigen-decomposition uses fixed-capacity storage to stay allocation-free).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <optional>

#include "holotrack/control/constraint_feedback.hpp"
#include "holotrack/control/controller.hpp"
#include "holotrack/control/distance_constraints.hpp"
#include "holotrack/control/manipulability_model.hpp"
#include "holotrack/control/remote_centre_rows.hpp"
#include "holotrack/control/settings.hpp"
#include "holotrack/control/tip_task.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/solvers/dense_qp.hpp"

namespace holotrack::control {

class QpControl final : public Controller {
 public:
  static constexpr int max_dof = 32;
  // rho of the elastic QP, (m/s)^-2: 1 mm/s of residual costs 0.5. Large keeps the constraint velocity nearly met
  // when it cannot be met exactly; larger makes the elastic QP ill-conditioned. (The SQP's rho, of the same value,
  // weighs a position residual: solvers::SqpSolverSettings::elastic_weight.)
  static constexpr double elastic_weight = 1e6;

  // Validates the problem and the settings (throws holotrack::Error), allocates every buffer.
  QpControl(const task::TrackingProblem& problem, const QpSettings& settings);

  std::string name() const override { return "qp"; }
  void step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s, const Eigen::Ref<const Eigen::VectorXd>& u_prev,
            Command& command) noexcept override;
  void reset() noexcept override;  // the next solve starts cold; the held orientation is forgotten

  // The QP of the last step, for inspection: H (convexified), g, E u = e, lower <= u <= upper.
  const Eigen::MatrixXd& hessian() const { return H_; }
  const Eigen::VectorXd& gradient() const { return g_; }
  const Eigen::MatrixXd& equality_matrix() const { return E_; }
  const Eigen::VectorXd& equality_rhs() const { return e_; }
  const Eigen::VectorXd& lower_bounds() const { return lower_; }
  const Eigen::VectorXd& upper_bounds() const { return upper_; }
  // The unconvexified model Hessian -T H_W of the last step.
  const Eigen::MatrixXd& model_hessian() const { return H_model_; }
  bool elastic() const { return elastic_; }               // the last step solved the elastic problem
  const solvers::DenseQp& solver() const { return qp_; }  // multipliers of the last non-elastic solve
  const ManipulabilityModel& model() const { return model_; }
  const QpSettings& settings() const { return settings_; }
  const DistanceConstraints& distance_constraints() const { return distances_; }  // at the last step's theta

 private:
  using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_dof, max_dof>;

  void add_velocity_cost() noexcept;
  void build(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s);
  void convexify();

  task::TrackingProblem problem_;
  QpSettings settings_;
  int n_, k_, m_;  // m_: constraint rows, with the remote centre's
  double k_c_;     // constraint feedback gain (1/s)
  ConstraintDrift drift_;
  std::optional<RemoteCentreRows> rcm_rows_;
  kinematics::Workspace kin_;
  TipTask tip_task_;
  ManipulabilityModel model_;
  solvers::DenseQp qp_, elastic_qp_;
  Eigen::SelfAdjointEigenSolver<Square> eigen_;
  Square square_, scaled_vectors_;
  Eigen::MatrixXd H_, H_model_, E_, H_elastic_, no_rows_, no_equalities_;
  Eigen::VectorXd g_, e_, lower_, upper_, g_elastic_, work_eq_, no_rhs_;
  DistanceConstraints distances_;
  Eigen::VectorXd damper_lower_, damper_upper_;  // sides of the velocity-damper rows (upper: +inf)
  bool elastic_ = false;
  bool cold_start_ = true;
};

}  // namespace holotrack::control
