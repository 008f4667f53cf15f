#include "holotrack/control/horizon_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/control/constraint_residual.hpp"
#include "holotrack/control/joint_limit_potential.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"

namespace holotrack::control {
namespace {

// Each interval [lower_i, upper_i] cut to [lo(i), hi(i)]; where the two miss each other, both ends at point(i),
// which the caller takes from the box that wins.
template <class Lo, class Hi, class Point>
void cut_to(Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper, Lo lo, Hi hi, Point point) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double a = std::max(lower[i], lo(i)), b = std::min(upper[i], hi(i));
    if (a <= b) {
      lower[i] = a, upper[i] = b;
    } else {
      const double p = point(i);
      lower[i] = upper[i] = p;
    }
  }
}

// The least margin per stage: a plan on the edge of its rows turns infeasible when the measured angles are off the
// prediction by rounding alone (measured: 3e-7 rad off after 20 periods of a 1 MHz velocity loop made 14 steps of
// the N = 20 4.5 study fail; 1e-6 made every step solve).
constexpr double kLimitMarginFloor_rad = 1e-6;

// m of the joint-limit rows: stage k keeps k m inside the limits (settings.hpp, velocity_lag_s).
double limit_margin_rad(const SqpSettings& settings) {
  return kLimitMarginFloor_rad + settings.epsilon_radps * settings.velocity_lag_s;
}

int max_constraint_rows(const task::TrackingProblem& problem) {
  int rows = 0;
  for (const auto& c : problem.constraints) rows = std::max(rows, c.rows());
  return std::max(rows, 1);
}

}  // namespace

// Braking by epsilon per period from speed u covers D(u) = T u (u - epsilon) / (2 epsilon) <= T u^2 / (2 epsilon)
// beyond theta_N, so b u bounds it on [0, v_max] when b >= T v_max / (2 epsilon). The plan shifted by one stage
// with a braking last stage (u - epsilon) meets the terminal row again, with the margin m to spare for the arm's
// deviation, when T (u - epsilon) + b (u - epsilon) + m <= b u, i.e. b >= (T (v_max - epsilon) + m) / epsilon.
// b is the larger of the two.
double braking_coefficient_s(double period_s, double velocity_max_radps, double epsilon_radps, double margin_rad) {
  const double T = period_s, v = velocity_max_radps, eps = epsilon_radps;
  return std::max(T * (v - eps) + margin_rad, T * v / 2.0) / eps;
}

HorizonProblem::HorizonProblem(const task::TrackingProblem& problem, const SqpSettings& settings)
    : problem_(problem),
      settings_(settings),
      N_(settings.horizon),
      n_(problem.dof()),
      rows_track_(problem.task_rows()),
      rows_constraints_(problem.constraint_rows()),
      rows_rcm_(problem.remote_centre_rows()),
      period_s_(problem.period_s),
      k_c_(problem.constraints.empty() ? 0.0 : problem.constraint_gain_per_s()),
      error_ratio_(settings.tracking_gain_per_s > 0.0
                       ? std::clamp(1.0 - settings.tracking_gain_per_s * problem.period_s, 0.0, 1.0)
                       : 0.0),
      chain_length_m_(manipulability::chain_length_m(*problem.robot, problem.tip)),
      ws_(*problem.robot),
      tip_volume_(3, problem.dof()),
      thesis_volume_(problem.task_rows(), problem.dof()),
      tip_J_(kinematics::Matrix6X::Zero(6, n_)),
      index_objectives_(problem, settings.objective),
      rows_(Eigen::MatrixXd::Zero(N_ > 1 ? (2 * N_ - 1) * n_ : 0, N_ * n_)),
      quadratic_hessian_(Eigen::MatrixXd::Zero(N_ * n_, N_ * n_)),
      pd_m_(Eigen::MatrixXd::Zero(3, N_)),
      vd_(Eigen::MatrixXd::Zero(std::max(rows_constraints_, 1), N_)),
      rpy_d_(Eigen::Matrix3Xd::Zero(3, N_)),
      drift_(problem),
      orientation_(problem),
      analytic_J_(kinematics::Matrix6X::Zero(6, n_)),
      vd_integral_(Eigen::VectorXd::Zero(rows_constraints_)),
      drift_ahead_(Eigen::VectorXd::Zero(rows_constraints_)),
      angle_grad_(Eigen::MatrixXd::Zero(problem.dof(), N_)),
      theta_(Eigen::VectorXd::Zero(n_)),
      u_prev_(Eigen::VectorXd::Zero(n_)),
      theta_next_(Eigen::VectorXd::Zero(n_)),
      grad_theta_(Eigen::VectorXd::Zero(n_)),
      grad_u_(Eigen::VectorXd::Zero(n_)),
      suffix_(Eigen::VectorXd::Zero(n_)),
      residual_(Eigen::VectorXd::Zero(max_constraint_rows(problem))),
      work_n_(Eigen::VectorXd::Zero(n_)),
      guard_lower_(Eigen::VectorXd::Zero(n_)),
      guard_upper_(Eigen::VectorXd::Zero(n_)),
      stage_block_(Eigen::MatrixXd::Zero(rows_track_ + rows_constraints_ + rows_rcm_, n_)),
      rows_derivative_(Eigen::MatrixXd::Zero(max_constraint_rows(problem), n_)),
      distances_(problem, problem.obstacles.constrains()),
      row_lower_(Eigen::VectorXd::Zero(rows_.rows())),
      row_upper_(Eigen::VectorXd::Zero(rows_.rows())),
      no_h_(Eigen::VectorXd::Zero(0)),
      no_h_jacobian_(Eigen::MatrixXd::Zero(0, N_ * n_)),
      scratch_grad_(Eigen::VectorXd::Zero(N_ * n_)),
      scratch_c_(Eigen::VectorXd::Zero(N_ * stage_equalities())),
      scratch_jacobian_(Eigen::MatrixXd::Zero(N_ * stage_equalities(), N_ * n_)) {
  constrained_.reserve(problem.constraints.size());
  for (const auto& c : problem.constraints)
    constrained_.emplace_back(*problem.robot, problem.tip, c, problem.position_only);
  if (problem.remote_centre) rcm_rows_.emplace(*problem.robot, *problem.remote_centre);
  const double T = period_s_;
  const int trust = (N_ - 1) * n_;
  for (int k = 1; k < N_; ++k)
    for (int i = 0; i < n_; ++i) {
      const int r = (k - 1) * n_ + i;
      rows_(r, k * n_ + i) = 1.0;  // u_k - u_k-1 (trust box between stages)
      rows_(r, (k - 1) * n_ + i) = -1.0;
      for (int j = 0; j <= k; ++j) rows_(trust + r, j * n_ + i) = T;  // theta_k+1 - theta = T sum_j<=k u_j
    }
  if (N_ > 1) {
    const auto& vmax = problem.robot->limits().velocity_max;
    for (int i = 0; i < n_; ++i) {
      const int r = 2 * trust + i;
      for (int j = 0; j < N_; ++j) rows_(r, j * n_ + i) = T;
      rows_(r, (N_ - 1) * n_ + i) +=
          braking_coefficient_s(T, vmax[i], settings_.epsilon_radps, limit_margin_rad(settings_));
    }
  }
  // 2 w_v I + 2 w_s D'D, D the differences u_k - u_k-1 (u_-1 = u_prev is data).
  const double wv = settings_.objective.velocity_norm, ws = settings_.smoothing_weight;
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < n_; ++i) {
      const int a = k * n_ + i;
      quadratic_hessian_(a, a) = 2.0 * wv + 2.0 * ws * (k + 1 < N_ ? 2.0 : 1.0);
      if (k + 1 < N_) quadratic_hessian_(a, a + n_) = quadratic_hessian_(a + n_, a) = -2.0 * ws;
    }
}

void HorizonProblem::set_step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t_s,
                              const Eigen::Ref<const Eigen::VectorXd>& u_prev, Eigen::Ref<Eigen::VectorXd> lower,
                              Eigen::Ref<Eigen::VectorXd> upper) {
  Eigen::VectorXd& row_lower = row_lower_;
  Eigen::VectorXd& row_upper = row_upper_;
  theta_ = theta;
  u_prev_ = u_prev;
  const auto& limits = problem_.robot->limits();
  for (int k = 0; k < N_; ++k) {
    const double t_k = t_s + (k + 1) * period_s_;
    Eigen::Vector3d velocity;
    problem_.trajectory->evaluate(t_k, pd_m_.col(k), velocity);
    int row = 0;
    for (const auto& c : problem_.constraints) {
      c.vd.evaluate(t_k, vd_.col(k).segment(row, c.rows()));
      row += c.rows();
    }
  }
  if (error_ratio_ > 0.0) {  // the tracking feedback (settings.hpp): stage k asks p_d - FK = r^(k+1) e, e measured now
    Eigen::Vector3d pd_now, velocity;
    problem_.trajectory->evaluate(t_s, pd_now, velocity);
    kinematics::compute_forward(*problem_.robot, theta, ws_);
    const Eigen::Vector3d e = pd_now - kinematics::point_position_m(ws_, problem_.tip);
    double r = 1.0;
    for (int k = 0; k < N_; ++k) {
      r *= error_ratio_;
      pd_m_.col(k) -= r * e;
    }
  }
  if (rows_track_ == 6) {  // phi_d at every stage; a held orientation is the tip's at the first step
    Eigen::Vector3d current = Eigen::Vector3d::Zero(), rate;
    if (orientation_.holds() && !orientation_.latched()) {
      kinematics::compute_forward(*problem_.robot, theta, ws_);
      current = kinematics::rpy_from_rotation(kinematics::point_rotation(ws_, problem_.tip));
    }
    for (int k = 0; k < N_; ++k) orientation_.desired(t_s + (k + 1) * period_s_, current, rpy_d_.col(k), rate);
  }
  if (rows_constraints_ > 0) {  // the constraint feedback of every stage (header): r_k from the drift ahead
    kinematics::compute_forward(*problem_.robot, theta, ws_);
    drift_.update(ws_, t_s);
    if (k_c_ != 0.0) {
      drift_ahead_ = drift_.drift();
      for (int k = 0; k < N_; ++k) {
        const double t_a = t_s + k * period_s_;
        int row = 0;
        for (const auto& c : problem_.constraints) {
          c.vd.integrate(t_a, t_a + period_s_, vd_integral_.segment(row, c.rows()));
          row += c.rows();
        }
        auto target = vd_.col(k).head(rows_constraints_);
        drift_.end_of_period_target(k_c_, period_s_, drift_ahead_, vd_integral_, target);
        drift_ahead_ += vd_integral_;
        drift_ahead_.noalias() -= period_s_ * target;
      }
    }
  }
  // Stage 0: eqs 3.84c-d and the trust box (the physical box wins where they do not meet).
  command_box(limits, theta, period_s_, lower.head(n_), upper.head(n_));
  const double eps = settings_.epsilon_radps;
  cut_to(
      lower.head(n_), upper.head(n_), [&](Eigen::Index i) { return u_prev[i] - eps; },
      [&](Eigen::Index i) { return u_prev[i] + eps; },
      [&](Eigen::Index i) { return std::clamp(u_prev[i], lower[i], upper[i]); });
  for (int k = 1; k < N_; ++k) {
    lower.segment(k * n_, n_) = -limits.velocity_max;
    upper.segment(k * n_, n_) = limits.velocity_max;
  }
  // Rows: the trust box between stages, and theta^- <= theta_k+1 <= theta^+ (relaxed to "no further out" for
  // a joint that is already outside its range, which the stage-0 box brings back).
  const int trust = (N_ - 1) * n_;
  // Constraint tightening: stage k keeps k margin inside the limits, so the shifted plan (stage k -> k - 1) meets
  // the next period's rows with `margin` to spare for an arm that ends the period that far off the prediction.
  const double margin = limit_margin_rad(settings_);
  for (int k = 1; k < N_; ++k)
    for (int i = 0; i < n_; ++i) {
      const int r = (k - 1) * n_ + i;
      const double m = margin * k;
      row_lower[r] = -eps, row_upper[r] = eps;
      row_lower[trust + r] = std::min(limits.position_lower[i] + m - theta[i], 0.0);
      row_upper[trust + r] = std::max(limits.position_upper[i] - m - theta[i], 0.0);
    }
  if (N_ > 1)
    for (int i = 0; i < n_; ++i) {
      const double m = margin * N_;
      row_lower[2 * trust + i] = std::min(limits.position_lower[i] + m - theta[i], 0.0);
      row_upper[2 * trust + i] = std::max(limits.position_upper[i] - m - theta[i], 0.0);
    }
}

void HorizonProblem::set_step(const Eigen::Ref<const Eigen::VectorXd>& theta,
                              const Eigen::Ref<const Eigen::VectorXd>& measured_theta, double t_s,
                              const Eigen::Ref<const Eigen::VectorXd>& u_prev, Eigen::Ref<Eigen::VectorXd> lower,
                              Eigen::Ref<Eigen::VectorXd> upper) {
  set_step(theta, t_s, u_prev, lower, upper);
  command_box(problem_.robot->limits(), measured_theta, period_s_, guard_lower_, guard_upper_);
  cut_to(
      lower.head(n_), upper.head(n_), [&](Eigen::Index i) { return guard_lower_[i]; },
      [&](Eigen::Index i) { return guard_upper_[i]; },
      [&](Eigen::Index i) { return std::clamp(lower[i], guard_lower_[i], guard_upper_[i]); });
}

void HorizonProblem::stage_kinematics(const Eigen::Ref<const Eigen::VectorXd>& theta_next, bool gradients) {
  kinematics::compute_forward(*problem_.robot, theta_next, ws_);
  const bool need_objective_indexes = gradients && settings_.objective.thesis > 0.0;
  for (std::size_t i = 0; i < constrained_.size(); ++i)
    constrained_[i].compute(ws_, i == 0 && need_objective_indexes
                                     ? manipulability::ConstrainedJacobian::Level::Gradients
                                     : manipulability::ConstrainedJacobian::Level::ConstraintRows);
  if (need_objective_indexes && !constrained_.empty()) {
    tip_J_at_ = &constrained_.front().tip_jacobian();  // computed on the way to w_r
  } else {
    kinematics::point_jacobian(*problem_.robot, ws_, problem_.tip, tip_J_);
    tip_J_at_ = &tip_J_;
  }
}

double HorizonProblem::objective_terms(const Eigen::Ref<const Eigen::VectorXd>& u,
                                       Eigen::Ref<Eigen::VectorXd> grad_theta, Eigen::Ref<Eigen::VectorXd> grad_u) {
  const SqpObjectiveWeights& w = settings_.objective;
  const double alpha = settings_.alpha;
  double f = 0.0;
  grad_theta.setZero();
  grad_u.setZero();
  const kinematics::Matrix6X& tip_J = *tip_J_at_;
  // The rows each term sees (header): eq 3.83's the task's rows S, the named terms the position rows.
  const bool tip_thesis = constrained_.empty() && w.thesis > 0.0;  // Table 3.4: -w of the tip without constraints
  const bool thesis_at_position_rows = tip_thesis && rows_track_ == 3;
  if (w.thesis > 0.0 && !constrained_.empty()) {  // eq 3.83 with 3.81-3.82 at theta_k+1
    const auto& first = constrained_.front();
    f -= w.thesis * ((1.0 - alpha) * first.w_b() + alpha * first.w_r());
    grad_theta.noalias() -= w.thesis * ((1.0 - alpha) * first.grad_w_b() + alpha * first.grad_w_r());
  }
  if (tip_thesis && !thesis_at_position_rows) {  // -w(S J_e) with the full pose's 6 rows; dw/dq_j = w <X, dJ/dq_j>
    const double w6 = thesis_volume_.compute(tip_J, true);
    kinematics::contract_jacobian_derivatives(*problem_.robot, tip_J, thesis_volume_.dual(), work_n_);
    f -= w.thesis * w6;
    grad_theta.noalias() -= (w.thesis * w6) * work_n_;
  }
  const double tip_weight = w.tip_manipulability + (thesis_at_position_rows ? w.thesis : 0.0);
  if (tip_weight > 0.0 || w.relative_manipulability > 0.0) {  // -w(S J_e), eq 2.49; dw/dq_j = w <X, dJ/dq_j>
    const double tip_w = tip_volume_.compute(tip_J.topRows<3>(), true);
    kinematics::contract_jacobian_derivatives(*problem_.robot, tip_J, tip_volume_.dual(), work_n_);
    // work_n_ = <X, dJ/dq_j> = (dw/dq_j) / w
    f -= tip_weight * tip_w;
    grad_theta.noalias() -= (tip_weight * tip_w) * work_n_;
    if (w.relative_manipulability > 0.0 && tip_w > 0.0) {
      // w_n = (w^2)^(1/3) / l_w^2 (3 position rows, manipulability::relative_manipulability);
      // dw_n/dq = (2/3) w_n (dw/dq) / w = (2/3) w_n <X, dJ/dq>.
      const double wn = std::cbrt(tip_w * tip_w) / (chain_length_m_ * chain_length_m_);
      f -= w.relative_manipulability * wn;
      grad_theta.noalias() -= (w.relative_manipulability * 2.0 / 3.0 * wn) * work_n_;
    }
  }
  if (w.joint_limit_distance > 0.0) {  // -beta(theta), Table 3.4
    const auto& limits = problem_.robot->limits();
    f -= w.joint_limit_distance * joint_limit_potential(limits, theta_next_);
    joint_limit_potential_gradient(limits, theta_next_, work_n_);
    grad_theta.noalias() -= w.joint_limit_distance * work_n_;
  }
  if (w.velocity_norm > 0.0) {  // |u|^2
    f += w.velocity_norm * u.squaredNorm();
    grad_u.noalias() += 2.0 * w.velocity_norm * u;
  }
  if (index_objectives_.active()) f += index_objectives_.add_terms(ws_, theta_next_, tip_J, grad_theta);
  return f;
}

double HorizonProblem::stage_objective(const Eigen::Ref<const Eigen::VectorXd>& theta_next,
                                       const Eigen::Ref<const Eigen::VectorXd>& u,
                                       Eigen::Ref<Eigen::VectorXd> grad_theta, Eigen::Ref<Eigen::VectorXd> grad_u) {
  theta_next_ = theta_next;
  stage_kinematics(theta_next_, true);
  return objective_terms(u, grad_theta, grad_u);
}

double HorizonProblem::evaluate(const Eigen::Ref<const Eigen::VectorXd>& U, Eigen::Ref<Eigen::VectorXd> grad,
                                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  return evaluate_all(U, grad, c, jacobian, no_h_, no_h_jacobian_);
}

void HorizonProblem::evaluate_inequalities(const Eigen::Ref<const Eigen::VectorXd>& U, Eigen::Ref<Eigen::VectorXd> h,
                                           Eigen::Ref<Eigen::MatrixXd> h_jacobian) {
  evaluate_all(U, scratch_grad_, scratch_c_, scratch_jacobian_, h, h_jacobian);
}

double HorizonProblem::evaluate_all(const Eigen::Ref<const Eigen::VectorXd>& U, Eigen::Ref<Eigen::VectorXd> grad,
                                    Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> jacobian,
                                    Eigen::Ref<Eigen::VectorXd> h, Eigen::Ref<Eigen::MatrixXd> h_jacobian) {
  const double T = period_s_;
  const int pairs = distances_.pairs();
  const bool with_h = pairs > 0 && h.size() > 0;
  if (with_h) h_jacobian.setZero();
  const int me = stage_equalities();
  const double ws = settings_.smoothing_weight;
  double f = 0.0;
  jacobian.setZero();
  theta_next_ = theta_;
  for (int k = 0; k < N_; ++k) {
    const auto uk = U.segment(k * n_, n_);
    theta_next_.noalias() += T * uk;  // theta_k+1 = theta + T sum_j<=k u_j
    stage_kinematics(theta_next_, true);
    f += objective_terms(uk, grad_theta_, grad_u_);
    grad.segment(k * n_, n_) = grad_u_;
    angle_grad_.col(k) = T * grad_theta_;  // reaches u_0..u_k (suffix sum below)
    // eq 3.84a: p_d - FK(theta_k+1); d/du_j = -T J_v(theta_k+1) for j <= k.
    auto ck = c.segment(k * me, me);
    ck.head<3>() = pd_m_.col(k) - kinematics::point_position_m(ws_, problem_.tip);
    stage_block_.topRows<3>() = -T * tip_J_at_->topRows<3>();
    if (rows_track_ == 6) {  // wrap(phi_d - RPY(theta_k+1)); d/du_j = -T E^-1 J_omega(theta_k+1) for j <= k
      ck.segment<3>(3) = orientation_error(ws_, problem_.tip, rpy_d_.col(k), *tip_J_at_, analytic_J_);
      stage_block_.middleRows<3>(3) = -T * analytic_J_.bottomRows<3>();
    }
    // eq 3.84b: A(theta_k+1) u_k,1..b - r_k; d/du_j = T (dA/dq) u_k,1..b for j <= k, + A on u_k itself.
    int row = rows_track_;
    for (const auto& cj : constrained_) {
      const int m = cj.m(), b = cj.b();
      const auto ub = uk.head(b);
      ck.segment(row, m).noalias() = cj.constraint_rows() * ub;
      ck.segment(row, m) -= vd_.col(k).segment(row - rows_track_, m);
      auto dAu = rows_derivative_.topRows(m);
      cj.constraint_rows_derivative_times(ws_, ub, dAu);
      stage_block_.middleRows(row, m) = T * dAu;
      row += m;
    }
    if (rcm_rows_) {  // e_rcm(theta_k+1) = 0; d/du_j = T J_rcm(theta_k+1) for j <= k
      rcm_rows_->compute(ws_, true);
      ck.segment(row, rows_rcm_) = rcm_rows_->error();
      stage_block_.middleRows(row, rows_rcm_) = T * rcm_rows_->jacobian();
    }
    for (int j = 0; j <= k; ++j) jacobian.block(k * me, j * n_, me, n_) = stage_block_;
    if (with_h) {  // d_i(theta_k+1) - d_s >= 0; d/du_j = T grad_theta d_i(theta_k+1) for j <= k
      distances_.compute(ws_, true);
      h.segment(k * pairs, pairs) = distances_.distances().array() - problem_.obstacles.min_distance_m;
      for (int j = 0; j <= k; ++j) h_jacobian.block(k * pairs, j * n_, pairs, n_) = T * distances_.rows();
    }
    row = rows_track_;
    for (const auto& cj : constrained_) {
      jacobian.block(k * me + row, k * n_, cj.m(), cj.b()) += cj.constraint_rows();
      row += cj.m();
    }
    if (ws > 0.0) {  // w_s |u_k - u_k-1|^2, u_-1 = u_prev
      if (k == 0)
        work_n_ = uk - u_prev_;
      else
        work_n_ = uk - U.segment((k - 1) * n_, n_);
      f += ws * work_n_.squaredNorm();
      grad.segment(k * n_, n_).noalias() += 2.0 * ws * work_n_;
      if (k > 0) grad.segment((k - 1) * n_, n_).noalias() -= 2.0 * ws * work_n_;
    }
  }
  suffix_.setZero();
  for (int k = N_ - 1; k >= 0; --k) {
    suffix_ += angle_grad_.col(k);
    grad.segment(k * n_, n_) += suffix_;
  }
  return f;
}

void HorizonProblem::first_stage_residuals(const Eigen::Ref<const Eigen::VectorXd>& u0, double& tracking_m,
                                           double& constraint) {
  theta_next_ = theta_ + u0 * period_s_;
  kinematics::compute_forward(*problem_.robot, theta_next_, ws_);
  tracking_m = (pd_m_.col(0) - kinematics::point_position_m(ws_, problem_.tip)).lpNorm<Eigen::Infinity>();
  if (rows_track_ == 6)
    tracking_m = std::max(tracking_m, orientation_error(ws_, problem_.tip, rpy_d_.col(0)).lpNorm<Eigen::Infinity>());
  constraint = constraint_residual(ws_, constrained_, rcm_rows_, u0, vd_.col(0), residual_);
}

}  // namespace holotrack::control
