#include "holotrack/control/sqp_step_problem.hpp"

#include <algorithm>
#include <cmath>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/control/constraint_residual.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::control {
namespace {

int max_constraint_rows(const task::TrackingProblem& problem) {
  int rows = 0;
  for (const auto& c : problem.constraints) rows = std::max(rows, c.rows());
  return rows;
}

}  // namespace

SqpStepProblem::SqpStepProblem(const task::TrackingProblem& problem, const SqpSettings& settings)
    : problem_(problem),
      settings_(settings),
      n_(problem.dof()),
      rows_track_(problem.task_rows()),
      rows_constraints_(problem.constraint_rows()),
      rows_rcm_(problem.remote_centre_rows()),
      k_c_(problem.constraint_gain_per_s()),
      ws_(*problem.robot),
      drift_(problem),
      tip_volume_(problem.task_rows(), problem.dof()),
      tip_J_(kinematics::Matrix6X::Zero(6, n_)),

      theta_(Eigen::VectorXd::Zero(n_)),
      u_prev_(Eigen::VectorXd::Zero(n_)),
      theta_next_(Eigen::VectorXd::Zero(n_)),
      vd_(Eigen::VectorXd::Zero(rows_constraints_)),
      vd_integral_(Eigen::VectorXd::Zero(rows_constraints_)),
      residual_(Eigen::VectorXd::Zero(rows_constraints_)),
      rows_derivative_(Eigen::MatrixXd::Zero(max_constraint_rows(problem), n_)),
      pd_next_m_(Eigen::Vector3d::Zero()),
      orientation_(problem),
      analytic_J_(kinematics::Matrix6X::Zero(6, n_)),
      distances_(problem, problem.obstacles.constrains()),
      period_s_(problem.period_s) {
  constrained_.reserve(problem.constraints.size());
  for (const auto& c : problem.constraints) constrained_.emplace_back(*problem.robot, problem.tip, c, problem.position_only);
  if (problem.remote_centre) rcm_rows_.emplace(*problem.robot, *problem.remote_centre);
}

void SqpStepProblem::set_step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                              const Eigen::Ref<const Eigen::VectorXd>& u_prev, Eigen::Ref<Eigen::VectorXd> lower,
                              Eigen::Ref<Eigen::VectorXd> upper) {
  theta_ = theta;
  u_prev_ = u_prev;
  const double t_next = t_s + period_s_;
  Eigen::Vector3d velocity;
  problem_.trajectory->evaluate(t_next, pd_next_m_, velocity);
  if (rows_track_ == 6) {
    Eigen::Vector3d current = Eigen::Vector3d::Zero();
    if (orientation_.holds() && !orientation_.latched()) {  // the held orientation: the tip's at the first step
      kinematics::compute_forward(*problem_.robot, theta, ws_);
      current = kinematics::rpy_from_rotation(kinematics::point_rotation(ws_, problem_.tip));
    }
    orientation_.desired(t_next, current, rpy_d_next_rad_, rpy_rate_work_);
  }
  int row = 0;
  for (const auto& c : problem_.constraints) {
    c.vd.evaluate(t_next, vd_.segment(row, c.rows()));
    c.vd.integrate(t_s, t_next, vd_integral_.segment(row, c.rows()));
    row += c.rows();
  }
  if (rows_constraints_ > 0) {
    kinematics::compute_forward(*problem_.robot, theta, ws_);
    drift_.update(ws_, t_s);
    drift_.end_of_period_target(k_c_, period_s_, drift_.drift(), vd_integral_, vd_);  // the feedback (header)
  }
  command_box(problem_.robot->limits(), theta, period_s_, lower, upper);
  const double eps = settings_.epsilon_radps;
  for (int i = 0; i < n_; ++i) {
    const double lo = std::max(lower[i], u_prev[i] - eps), hi = std::min(upper[i], u_prev[i] + eps);
    if (lo <= hi) {
      lower[i] = lo, upper[i] = hi;
    } else {  // the physical box wins: hold u at its point nearest the trust box
      lower[i] = upper[i] = std::clamp(u_prev[i], lower[i], upper[i]);
    }
  }
}

double SqpStepProblem::evaluate(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> grad,
                                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const double T = period_s_;
  theta_next_ = theta_ + u * T;  // the joint angles at the end of the period
  kinematics::compute_forward(*problem_.robot, theta_next_, ws_);
  const double alpha = settings_.alpha;
  double f = 0.0;
  const kinematics::Matrix6X* Je = nullptr;
  if (constrained_.empty()) {
    kinematics::point_jacobian(*problem_.robot, ws_, problem_.tip, tip_J_);
    const double w = tip_volume_.compute(tip_J_.topRows(rows_track_), true);
    f = -w;
    // dw/dtheta_j = w <X, dJ/dq_j>, one contraction of the tip's kinematic Hessian.
    kinematics::contract_jacobian_derivatives(*problem_.robot, tip_J_, tip_volume_.dual(), grad);
    grad *= -T * w;
    Je = &tip_J_;
  } else {
    // The objective needs the first constraint's indexes and their gradients; the others only their rows.
    constrained_.front().compute(ws_, manipulability::ConstrainedJacobian::Level::Gradients);
    for (std::size_t i = 1; i < constrained_.size(); ++i)
      constrained_[i].compute(ws_, manipulability::ConstrainedJacobian::Level::ConstraintRows);
    const auto& first = constrained_.front();
    f = -(1.0 - alpha) * first.w_b() - alpha * first.w_r();                     // eq 3.83 with 3.81-3.82
    grad = -T * ((1.0 - alpha) * first.grad_w_b() + alpha * first.grad_w_r());  // chain rule through theta + uT
    Je = &first.tip_jacobian();
  }
  if (settings_.smoothing_weight > 0.0) {
    f += settings_.smoothing_weight * (u - u_prev_).squaredNorm();
    grad += 2.0 * settings_.smoothing_weight * (u - u_prev_);
  }
  // eq 3.85: p_d(t+T) - FK(theta + uT) = 0, d/du = -T J_v(theta + uT).
  c.head<3>() = pd_next_m_ - kinematics::point_position_m(ws_, problem_.tip);
  jacobian.topRows<3>() = -T * Je->topRows<3>();
  if (rows_track_ == 6) {  // wrap(phi_d(t+T) - RPY(theta + uT)) = 0, d/du = -T E^-1(phi) J_omega (eq 2.29)
    c.segment<3>(3) = orientation_error(ws_, problem_.tip, rpy_d_next_rad_, *Je, analytic_J_);
    jacobian.middleRows<3>(3) = -T * analytic_J_.bottomRows<3>();
  }
  // eq 3.84b: A(theta + uT) u_1..b - v_d(t+T) = 0, d/du_j = A e_j [j < b] + T (dA/dq_j) u_1..b.
  int row = rows_track_;
  for (const auto& cj : constrained_) {
    const int m = cj.m(), b = cj.b();
    const auto ub = u.head(b);
    c.segment(row, m).noalias() = cj.constraint_rows() * ub;
    c.segment(row, m) -= vd_.segment(row - rows_track_, m);
    auto block = jacobian.middleRows(row, m);
    auto dAu = rows_derivative_.topRows(m);
    cj.constraint_rows_derivative_times(ws_, ub, dAu);  // column j: (dA/dq_j) u_1..b, zero for j >= b
    block.setZero();
    block.leftCols(b) = cj.constraint_rows();
    block.leftCols(b) += T * dAu.leftCols(b);
    row += m;
  }
  if (rcm_rows_) {  // e_rcm(theta + uT) = 0, d/du = T J_rcm(theta + uT)
    rcm_rows_->compute(ws_, true);
    c.segment(row, rows_rcm_) = rcm_rows_->error();
    jacobian.middleRows(row, rows_rcm_) = T * rcm_rows_->jacobian();
  }
  return f;
}

void SqpStepProblem::evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> h,
                                           Eigen::Ref<Eigen::MatrixXd> jacobian) {
  // d_k(theta + uT) >= d_s, d/du = T G_k(theta + uT) (control/distance_constraints.hpp).
  theta_next_ = theta_ + u * period_s_;
  kinematics::compute_forward(*problem_.robot, theta_next_, ws_);
  distances_.compute(ws_, true);
  h = distances_.distances().array() - problem_.obstacles.min_distance_m;
  jacobian = period_s_ * distances_.rows();
}

void SqpStepProblem::residuals(const Eigen::Ref<const Eigen::VectorXd>& u, double& tracking_m, double& constraint) {
  theta_next_ = theta_ + u * period_s_;
  kinematics::compute_forward(*problem_.robot, theta_next_, ws_);
  tracking_m = (pd_next_m_ - kinematics::point_position_m(ws_, problem_.tip)).lpNorm<Eigen::Infinity>();
  if (rows_track_ == 6) {
    tracking_m = std::max(tracking_m, orientation_error(ws_, problem_.tip, rpy_d_next_rad_).lpNorm<Eigen::Infinity>());
  }
  constraint = constraint_residual(ws_, constrained_, rcm_rows_, u, vd_, residual_);
}

}  // namespace holotrack::control
