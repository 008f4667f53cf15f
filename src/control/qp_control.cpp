#include "holotrack/control/qp_control.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/error.hpp"

namespace holotrack::control {
namespace {

const task::TrackingProblem& validated(const task::TrackingProblem& problem, const QpSettings& settings) {
  problem.validate("");
  settings.validate("", "qp");
  if (problem.dof() > QpControl::max_dof)
    throw Error({"", 0, "model"}, "expected at most " + std::to_string(QpControl::max_dof) +
                                      " joints for the QP method, got " + std::to_string(problem.dof()));
  return problem;
}

// Exact symmetry (DenseQp factorises the lower triangle and measures residuals with all of H).
void symmetrise(Eigen::MatrixXd& H) {
  for (Eigen::Index j = 0; j < H.cols(); ++j)
    for (Eigen::Index i = j + 1; i < H.rows(); ++i) H(i, j) = H(j, i) = 0.5 * (H(i, j) + H(j, i));
}

}  // namespace

QpControl::QpControl(const task::TrackingProblem& problem, const QpSettings& settings)
    : problem_(validated(problem, settings)),
      settings_(settings),
      n_(problem_.dof()),
      k_(problem_.task_rows()),
      m_(problem_.constraint_rows() + problem_.remote_centre_rows()),
      k_c_(problem_.constraint_gain_per_s()),
      drift_(problem_),
      kin_(*problem_.robot),
      tip_task_(problem_),
      model_(problem_, settings.alpha_b, settings.alpha_r, settings.derivatives, settings.fd_delta_rad),
      qp_(n_, k_ + m_, problem_.obstacles.constrains() ? problem_.obstacles.pairs() : 0),
      elastic_qp_(n_, 0, problem_.obstacles.constrains() ? problem_.obstacles.pairs() : 0),
      eigen_(n_),
      square_(Square::Zero(n_, n_)),
      scaled_vectors_(Square::Zero(n_, n_)),
      H_(settings.regularization * Eigen::MatrixXd::Identity(n_, n_)),
      H_model_(Eigen::MatrixXd::Zero(n_, n_)),
      E_(Eigen::MatrixXd::Zero(k_ + m_, n_)),
      H_elastic_(Eigen::MatrixXd::Zero(n_, n_)),
      no_rows_(Eigen::MatrixXd::Zero(0, n_)),
      no_equalities_(Eigen::MatrixXd::Zero(0, n_)),
      g_(Eigen::VectorXd::Zero(n_)),
      e_(Eigen::VectorXd::Zero(k_ + m_)),
      lower_(Eigen::VectorXd::Zero(n_)),
      upper_(Eigen::VectorXd::Zero(n_)),
      g_elastic_(Eigen::VectorXd::Zero(n_)),
      work_eq_(Eigen::VectorXd::Zero(k_ + m_)),
      no_rhs_(Eigen::VectorXd::Zero(0)),
      distances_(problem_, problem_.obstacles.constrains()),
      damper_lower_(Eigen::VectorXd::Zero(distances_.pairs())),
      damper_upper_(Eigen::VectorXd::Constant(distances_.pairs(), INFINITY)) {
  if (problem_.remote_centre) rcm_rows_.emplace(*problem_.robot, *problem_.remote_centre);
}

void QpControl::reset() noexcept {
  cold_start_ = true;
  drift_.reset();
  tip_task_.reset();
}

void QpControl::convexify() {
  square_ = H_model_;
  eigen_.compute(square_);
  if (eigen_.info() != Eigen::Success) {
    H_ = settings_.regularization * Eigen::MatrixXd::Identity(n_, n_);
    return;
  }
  const auto& V = eigen_.eigenvectors();
  const auto& l = eigen_.eigenvalues();
  for (int i = 0; i < n_; ++i) scaled_vectors_.col(i) = V.col(i) * std::max(l[i], settings_.regularization);
  H_.noalias() = scaled_vectors_ * V.transpose();  // V diag(max(l, reg)) V'
  symmetrise(H_);
}

void QpControl::build(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s) {
  model_.compute(theta, kin_);  // leaves kin_ and every constrained Jacobian at theta
  tip_task_.evaluate(kin_, model_.tip_jacobian(), t_s);
  E_.topRows(k_) = tip_task_.jacobian();  // eq 3.28a
  e_.head(k_) = tip_task_.feedforward() + settings_.k1_per_s * tip_task_.error();
  int row = k_;
  for (int c = 0; c < model_.constraint_count(); ++c) {
    const auto& constraint = problem_.constraints[static_cast<std::size_t>(c)];
    const auto& A = model_.constrained(c).constraint_rows();
    E_.block(row, 0, A.rows(), A.cols()) = A;  // eq 3.28b; the columns after b stay 0
    constraint.vd.evaluate(t_s, e_.segment(row, A.rows()));
    row += static_cast<int>(A.rows());
  }
  if (model_.constraint_count() > 0) {
    drift_.update(kin_, t_s);
    drift_.add_correction(k_c_, e_.segment(k_, drift_.rows()));  // constraint feedback
  }
  if (rcm_rows_) {
    rcm_rows_->compute(kin_, true);
    E_.middleRows(row, task::RemoteCentre::rows) = rcm_rows_->jacobian();  // J_rcm u = -k_c e
    e_.segment(row, task::RemoteCentre::rows) = -k_c_ * rcm_rows_->error();
  }
  command_box(problem_.robot->limits(), theta, problem_.period_s, lower_, upper_);  // eqs 3.28c-d
  if (distances_.pairs() > 0) {  // velocity dampers at theta (kin_ is at theta)
    distances_.compute(kin_, true);
    distances_.damper_lower_bounds(damper_lower_);
  }
  if (!model_.weighted()) {
    H_model_.setZero();
    H_.setZero();
    H_.diagonal().setConstant(settings_.regularization);
    g_.setZero();
    return;
  }
  g_ = -model_.gradient();  // eq 3.27, rate form (header)
  H_model_ = -problem_.period_s * model_.hessian();
  if (!(g_.allFinite() && H_model_.allFinite())) {
    g_.setZero();
    H_model_.setZero();
  }
  convexify();
}

// + w_v |u|^2 (QpSettings::velocity_weight): H += 2 w_v I, after the convexification.
void QpControl::add_velocity_cost() noexcept {
  if (settings_.velocity_weight > 0.0) H_.diagonal().array() += 2.0 * settings_.velocity_weight;
}

void QpControl::step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                     const Eigen::Ref<const Eigen::VectorXd>&, Command& command) noexcept {
  const auto start = std::chrono::steady_clock::now();
  StepInfo info;
  elastic_ = false;
  if (command.u.size() != n_ || theta.size() != n_) {
    info.status = StepStatus::Fallback;  // a caller error: nothing can be written safely
    command.info = info;
    return;
  }
  auto& u = command.u;
  const bool finite_input = theta.allFinite() && std::isfinite(t_s);
  bool ok = finite_input;
  if (ok) {
    build(theta, t_s);
    add_velocity_cost();
    qp_.settings().warm_start = !cold_start_;
    elastic_qp_.settings().warm_start = !cold_start_;
    cold_start_ = false;
    const solvers::QpInfo result =
        qp_.solve(H_, g_, E_, e_, distances_.rows(), damper_lower_, damper_upper_, lower_, upper_, u);
    info.iterations = result.iterations;
    switch (result.status) {
      case solvers::QpStatus::Solved: info.status = StepStatus::Solved; break;
      case solvers::QpStatus::MaxIterations: info.status = StepStatus::MaxIterations; break;
      case solvers::QpStatus::Infeasible: {
        // Elastic problem: the equalities move into the objective with weight rho; bounds and dampers stay hard.
        H_elastic_.noalias() = E_.transpose() * E_;
        H_elastic_ *= elastic_weight;
        H_elastic_ += H_;
        symmetrise(H_elastic_);
        g_elastic_ = g_;
        g_elastic_.noalias() -= elastic_weight * (E_.transpose() * e_);
        const solvers::QpInfo relaxed =
            elastic_qp_.solve(H_elastic_, g_elastic_, no_equalities_, no_rhs_, distances_.rows(), damper_lower_,
                              damper_upper_, lower_, upper_, u);
        info.iterations += relaxed.iterations;
        elastic_ = true;
        if (relaxed.status == solvers::QpStatus::Solved)
          info.status = StepStatus::Infeasible;
        else if (relaxed.status == solvers::QpStatus::MaxIterations)
          info.status = StepStatus::MaxIterations;
        else
          ok = false;
        break;
      }
      case solvers::QpStatus::NonConvex:
      case solvers::QpStatus::InvalidInput: ok = false; break;
    }
    ok = ok && u.allFinite();
  }
  if (!ok) {
    u.setZero();
    info.status = StepStatus::Fallback;
  }
  info.guard_clipped = guard_command(problem_.robot->limits(), theta, problem_.period_s, u);
  if (finite_input) {
    work_eq_ = e_;
    work_eq_.noalias() -= E_ * u;
    info.tracking_residual_m = work_eq_.head(k_).norm();
    info.constraint_residual = work_eq_.tail(m_).norm();
  }
  info.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  command.info = info;
}

}  // namespace holotrack::control
