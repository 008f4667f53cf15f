#include "holotrack/control/kinematic_control.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/control/joint_limit_potential.hpp"
#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/thesis_fits.hpp"

namespace holotrack::control {
namespace {

// KC's constraint feedback may take at most this share of a joint's velocity limit through A^+.
constexpr double kMaxCorrectionShare = 0.1;

const task::TrackingProblem& validated(const task::TrackingProblem& problem, const KcSettings& settings) {
  problem.validate("");
  settings.validate(problem.task_rows(), "", "kc");
  KinematicControl::check_supported(problem, settings);
  return problem;
}

Eigen::Isometry3d frame_T_point(const model::PointOnLink& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = p.frame_R_point;
  t.translation() = p.offset_in_frame_m;
  return t;
}

// All constraints as one on their common link b, expressed at the first one's point F_c: a twist V_c at F_c
// gives V_k = Phi_k V_c at F_k (eq 2.40, constant on the rigid link), so D_k V_k = (D_k Phi_k) V_c.
task::HolonomicConstraint stack_constraints(const task::TrackingProblem& problem) {
  task::HolonomicConstraint stacked;
  stacked.name = "stacked";
  if (problem.constraints.empty()) {
    stacked.D = Eigen::MatrixXd::Zero(0, 6);
    stacked.vd = task::ConstraintVelocity::zero(0);
    return stacked;
  }
  const auto& first = problem.constraints.front();  // all on its link: support_problem() refused others
  stacked.point = first.point;
  stacked.D = Eigen::MatrixXd::Zero(problem.constraint_rows(), 6);
  const Eigen::Isometry3d first_inv = frame_T_point(first.point).inverse();
  int row = 0;
  for (const auto& c : problem.constraints) {
    const Eigen::Isometry3d c0_T_ck = first_inv * frame_T_point(c.point);
    stacked.D.middleRows(row, c.rows()) = c.D * kinematics::adjoint_to_child(c0_T_ck);
    row += c.rows();
  }
  stacked.vd = task::ConstraintVelocity::zero(row);
  const int m = row, b = first.frame();
  if (m >= b)
    throw Error({"", 0, "constraints"}, "expected fewer stacked constraint rows than joints up to frame " +
                                            std::to_string(b) + " (thesis 2.5), got " + std::to_string(m));
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(stacked.D.transpose());
  qr.setThreshold(1e-9);
  if (qr.rank() < m)
    throw Error({"", 0, "constraints"},
                "the constraints on frame " + std::to_string(b) + " are linearly dependent when stacked");
  return stacked;
}

}  // namespace

std::optional<task::RuleProblem> KinematicControl::support_problem(const task::TrackingProblem& problem,
                                                                   const KcSettings& settings) {
  auto at = [](task::FieldPath path, std::string message) {
    return task::RuleProblem{std::move(path), std::move(message)};
  };
  if (problem.obstacles.constrains())  // docs/obstacles.md: KC's pseudo-inverse solution has no place for inequalities
    return at({{"obstacles"}}, "expected qp or sqp with obstacles: kc has no inequality constraints");
  if (problem.remote_centre) {
    if (!problem.constraints.empty())
      return at({{"constraints", 0}}, "KC takes one constrained link: a remote centre (frame " +
                                          std::to_string(problem.remote_centre->frame()) +
                                          ") together with holonomic constraints needs qp or sqp");
    if (settings.k_b != 0.0 || settings.k_r != 0.0)
      return at({{"remote_centre"}},
                "KC with a remote centre does not climb w_b or w_r (their gradients for that constraint are not "
                "derived): set k_b and k_r to 0, or use qp or sqp");
    return std::nullopt;
  }
  if (settings.gradients == KcGradients::ThesisFit &&
      (problem.dof() != 7 || problem.constraints.empty() || problem.constraints.front().frame() != 4))
    return at({{"gradients"}},
              "expected the thesis' arm and constraint for gradients: thesis_fit (7 joints, a constraint on frame 4: "
              "the fits of eqs 4.11-4.12 hold for Baxter with b = 4 only), got " +
                  std::to_string(problem.dof()) + " joints" +
                  (problem.constraints.empty()
                       ? std::string(" and no constraint")
                       : " and a constraint on frame " + std::to_string(problem.constraints.front().frame())));
  for (std::size_t i = 0; i < problem.constraints.size(); ++i) {
    const auto& c = problem.constraints[i];
    if (c.frame() != problem.constraints.front().frame())
      return at({{"constraints", static_cast<int>(i)}},
                "KC supports constraints on one link only; use qp or sqp (the constrained Jacobian of thesis 2.5 has "
                "one link b; constraint '" +
                    problem.constraints.front().name + "' is on frame " +
                    std::to_string(problem.constraints.front().frame()) + ", '" + c.name + "' on frame " +
                    std::to_string(c.frame()) + ")");
  }
  return std::nullopt;
}

void KinematicControl::check_supported(const task::TrackingProblem& problem, const KcSettings& settings) {
  if (const auto bad = support_problem(problem, settings))
    throw Error({"", 0, problem.key_of(bad->path)}, bad->message);
}

KinematicControl::KinematicControl(const task::TrackingProblem& problem, const KcSettings& settings)
    : problem_(validated(problem, settings)),
      settings_(settings),
      stacked_(stack_constraints(problem_)),
      n_(problem_.dof()),
      k_(problem_.task_rows()),
      b_(stacked_.rows() > 0 ? stacked_.frame() : 0),
      m_(stacked_.rows()),
      constrained_(m_ > 0),
      rcm_(problem_.remote_centre.has_value()),
      k_c_(problem_.constraint_gain_per_s()),
      drift_(problem_),
      kin_(*problem_.robot),
      Je_(kinematics::Matrix6X::Zero(6, n_)),
      tip_task_(problem_),
      tip_volume_(*problem_.robot, problem_.tip, k_),
      pinv_e_(k_, n_, {settings.pinv_tolerance}),
      pinv_r_(constrained_ ? k_ : 1, constrained_ ? n_ - m_ : 1, {settings.pinv_tolerance}),
      pinv_b_(constrained_ ? k_ : 1, constrained_ ? b_ : 1, {settings.pinv_tolerance}),
      pinv_a_(constrained_ ? m_ : 1, constrained_ ? b_ : 1, {settings.pinv_tolerance}),
      frame_b_origin_(problem_.robot->point_on_frame("F_b", b_, Eigen::Vector3d::Zero())),
      Jb_(kinematics::Matrix6X::Zero(6, n_)),
      u_p_(Eigen::VectorXd::Zero(k_)),
      v_p_(Eigen::VectorXd::Zero(k_)),
      vd_(Eigen::VectorXd::Zero(m_)),
      x0_(Eigen::VectorXd::Zero(b_)),
      rhs_(Eigen::VectorXd::Zero(k_)),
      uc_(Eigen::VectorXd::Zero(n_ - m_)),
      mu_r_(Eigen::VectorXd::Zero(n_ - m_)),
      mu_b_(Eigen::VectorXd::Zero(b_)),
      fit_grad_w_b_(Eigen::VectorXd::Zero(n_)),
      fit_grad_w_r_(Eigen::VectorXd::Zero(n_)),
      grad_beta_(Eigen::VectorXd::Zero(n_)),
      work_n_(Eigen::VectorXd::Zero(n_)),
      work_b_(Eigen::VectorXd::Zero(b_)),
      work_k_(Eigen::VectorXd::Zero(k_)),
      work_m_(Eigen::VectorXd::Zero(m_)) {
  if (constrained_) cj_.emplace(*problem_.robot, problem_.tip, stacked_, problem_.position_only);
  if (rcm_) {
    rcm_rows_.emplace(*problem_.robot, *problem_.remote_centre);
    rcm_task_.emplace(k_, task::RemoteCentre::rows, n_, PseudoinverseSettings{settings.pinv_tolerance});
    rcm_target_ = Eigen::VectorXd::Zero(task::RemoteCentre::rows);
  }
}

void KinematicControl::reset() noexcept {
  tip_task_.reset();
  drift_.reset();
}

void KinematicControl::remote_centre_command(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                                             Eigen::Ref<Eigen::VectorXd> u) {
  kinematics::point_jacobian(*problem_.robot, kin_, problem_.tip, Je_);
  tip_task_.evaluate(kin_, Je_, t_s);
  u_p_ = settings_.kp_per_s.cwiseProduct(tip_task_.error()) + tip_task_.feedforward();  // eq 2.33
  rcm_rows_->compute(kin_, true);
  rcm_target_ = -k_c_ * rcm_rows_->error();  // J_rcm u = -k_c e
  const Eigen::VectorXd* phi = nullptr;
  if (settings_.k_joint_limits != 0.0) {
    joint_limit_potential_gradient(problem_.robot->limits(), theta, grad_beta_);
    grad_beta_ *= settings_.k_joint_limits;  // Table 3.4
    phi = &grad_beta_;
  }
  rcm_task_->solve(tip_task_.jacobian(), u_p_, rcm_rows_->jacobian(), rcm_target_, phi, u);
}

void KinematicControl::unconstrained_command(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                                             Eigen::Ref<Eigen::VectorXd> u) {
  const bool push_w = settings_.k_r != 0.0;
  if (push_w)
    tip_volume_.compute(kin_, true);
  else
    kinematics::point_jacobian(*problem_.robot, kin_, problem_.tip, Je_);
  const kinematics::Matrix6X& Je = push_w ? tip_volume_.tip_jacobian() : Je_;
  tip_task_.evaluate(kin_, Je, t_s);
  u_p_ = settings_.kp_per_s.cwiseProduct(tip_task_.error()) + tip_task_.feedforward();  // eq 2.33
  pinv_e_.compute(tip_task_.jacobian());
  pinv_e_.solve(u_p_, u);  // eq 2.34
  if (!push_w && settings_.k_joint_limits == 0.0) return;
  // Table 3.4: + (I - J^+ J) phi, phi = K_0 grad beta (+ k_r grad w).
  work_n_.setZero();
  if (settings_.k_joint_limits != 0.0) {
    joint_limit_potential_gradient(problem_.robot->limits(), theta, grad_beta_);
    work_n_ += settings_.k_joint_limits * grad_beta_;
  }
  if (push_w) work_n_ += settings_.k_r * tip_volume_.gradient();
  pinv_e_.project_to_null_space(work_n_, work_n_);
  u += work_n_;
}

void KinematicControl::constrained_command(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                                           Eigen::Ref<Eigen::VectorXd> u) {
  auto& cj = *cj_;
  const bool fits = settings_.gradients == KcGradients::ThesisFit;
  const bool with_gradients = !fits && (settings_.k_r != 0.0 || settings_.k_b != 0.0);
  cj.compute(kin_, with_gradients);
  if (fits) manipulability::thesis_fit_gradients(theta, fit_grad_w_b_, fit_grad_w_r_);  // eqs 4.11-4.12
  const Eigen::VectorXd& grad_w_b = fits ? fit_grad_w_b_ : cj.grad_w_b();
  const Eigen::VectorXd& grad_w_r = fits ? fit_grad_w_r_ : cj.grad_w_r();
  tip_task_.evaluate(kin_, cj.tip_jacobian(), t_s);
  u_p_ = settings_.kp_per_s.cwiseProduct(tip_task_.error()) + tip_task_.feedforward();  // eq 2.33
  tip_task_.analytic_to_geometric(u_p_, v_p_);

  int row = 0;
  for (const auto& c : problem_.constraints) {
    c.vd.evaluate(t_s, vd_.segment(row, c.rows()));
    row += c.rows();
  }
  rhs_ = v_p_;
  work_m_.setZero();
  drift_.add_correction(k_c_, work_m_);  // constraint feedback at the start of the period
  if (vd_.isZero(0.0) && work_m_.isZero(0.0)) {
    x0_.setZero();  // scleronomic (eq 3.4)
  } else {
    pinv_a_.compute(cj.constraint_rows());
    if (!work_m_.isZero(0.0)) {
      // The correction's own joint velocities A^+ (k_c drift), scaled to at most a tenth of the velocity limits: near
      // a singularity of A a small correction costs large joint velocities that the limits would clip.
      pinv_a_.solve(work_m_, x0_);
      double ratio = 0.0;
      const auto& v = problem_.robot->limits().velocity_max;
      for (int i = 0; i < b_; ++i) ratio = std::max(ratio, std::abs(x0_[i]) / v[i]);
      if (ratio > kMaxCorrectionShare) work_m_ *= kMaxCorrectionShare / ratio;
      vd_ += work_m_;
    }
    pinv_a_.solve(vd_, x0_);                                             // A^+ v_d (eq 3.6)
    rhs_.noalias() -= cj.tip_jacobian().topRows(k_).leftCols(b_) * x0_;  // what A^+ v_d already does at the tip
  }

  const auto& Z = cj.null_basis();
  pinv_r_.compute(cj.constrained_jacobian());
  pinv_r_.solve(rhs_, uc_);  // eq 3.12, first term
  work_n_.setZero();
  bool push = false;
  if (settings_.k_r != 0.0) {
    work_n_ += settings_.k_r * grad_w_r;  // eq 3.16
    push = true;
  }
  if (settings_.k_b != 0.0 && settings_.wb_push == WbPushMode::TaskNullSpace) {
    work_n_ += settings_.k_b * grad_w_b;
    push = true;
  }
  if (settings_.k_joint_limits != 0.0) {
    joint_limit_potential_gradient(problem_.robot->limits(), theta, grad_beta_);
    work_n_ += settings_.k_joint_limits * grad_beta_;  // Table 3.4
    push = true;
  }
  if (push) {
    // Chain rule into the reduced coordinates [u_f; u_b+1..n]: u = blkdiag(Z, I) [u_f; u_b+1..n] + const.
    mu_r_.head(b_ - m_).noalias() = Z.transpose() * work_n_.head(b_);
    mu_r_.tail(n_ - b_) = work_n_.tail(n_ - b_);
    pinv_r_.project_to_null_space(mu_r_, mu_r_);
    uc_ += mu_r_;  // eq 3.12, second term
  }
  u.head(b_).noalias() = Z * uc_.head(b_ - m_);  // eqs 3.4/3.6 in the consistent reading
  u.head(b_) += x0_;
  u.tail(n_ - b_) = uc_.tail(n_ - b_);
  if (settings_.k_b != 0.0 && settings_.wb_push == WbPushMode::JointSpace) {
    kinematics::point_jacobian(*problem_.robot, kin_, frame_b_origin_, Jb_);
    pinv_b_.compute(Jb_.topRows(k_).leftCols(b_));
    mu_b_ = settings_.k_b * grad_w_b.head(b_);  // eq 3.15
    pinv_b_.project_to_null_space(mu_b_, work_b_);
    u.head(b_) += work_b_;  // eqs 3.13-3.14, second term
  }
}

void KinematicControl::limit_velocity(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> u) {
  const auto& v = problem_.robot->limits().velocity_max;
  if (settings_.velocity_limits == VelocityLimitMode::Clamp) {
    for (int i = 0; i < n_; ++i) {  // Table 3.4
      const double clipped = std::clamp(u[i], -v[i], v[i]);
      if (clipped != u[i]) velocity_limited_ = true;
      u[i] = clipped;
    }
    return;
  }
  double ratio = 1.0;
  for (int i = 0; i < n_; ++i) ratio = std::max(ratio, std::abs(u[i]) / v[i]);
  if (ratio > 1.0) {
    u /= ratio;
    velocity_limited_ = true;
  }
}

void KinematicControl::step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                            const Eigen::Ref<const Eigen::VectorXd>&, Command& command) noexcept {
  const auto start = std::chrono::steady_clock::now();
  StepInfo info;
  velocity_limited_ = false;
  if (command.u.size() != n_ || theta.size() != n_) {
    info.status = StepStatus::Fallback;  // a caller error: nothing can be written safely
    command.info = info;
    return;
  }
  bool ok = theta.allFinite() && std::isfinite(t_s);
  if (ok) {
    kinematics::compute_forward(*problem_.robot, theta, kin_);
    if (constrained_) drift_.update(kin_, t_s);
    if (rcm_)
      remote_centre_command(theta, t_s, command.u);
    else if (constrained_)
      constrained_command(theta, t_s, command.u);
    else
      unconstrained_command(theta, t_s, command.u);
    ok = command.u.allFinite();
  }
  if (ok) {
    limit_velocity(theta, command.u);
  } else {
    command.u.setZero();
    info.status = StepStatus::Fallback;
  }
  info.guard_clipped = guard_command(problem_.robot->limits(), theta, problem_.period_s, command.u);
  if (ok) {
    work_k_ = u_p_;
    work_k_.noalias() -= tip_task_.jacobian() * command.u;
    info.tracking_residual_m = work_k_.norm();
    if (constrained_) {
      work_m_ = vd_;
      work_m_.noalias() -= cj_->constraint_rows() * command.u.head(b_);
      info.constraint_residual = work_m_.norm();
    }
    if (rcm_) {
      Eigen::Vector2d r = rcm_target_;
      r.noalias() -= rcm_rows_->jacobian() * command.u;
      info.constraint_residual = r.norm();
    }
    // The law's equalities (J u = u_p, eq 2.33; A u = v_d, eq 3.8) missed before the guard: the velocity
    // limits clipped the exact solution or the chain cannot meet them (too few joints, a singularity).
    // Reported as Infeasible; a step the guard changed is reported by guard_clipped already.
    constexpr double relative_tolerance = 1e-9;
    const bool missed = info.tracking_residual_m > relative_tolerance * (1.0 + u_p_.norm()) ||
                        (constrained_ && info.constraint_residual > relative_tolerance * (1.0 + vd_.norm())) ||
                        (rcm_ && info.constraint_residual > relative_tolerance * (1.0 + rcm_target_.norm()));
    if (info.status == StepStatus::Solved && !info.guard_clipped && missed) info.status = StepStatus::Infeasible;
  }
  info.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  command.info = info;
}

}  // namespace holotrack::control
