#include <algorithm>
#include <cmath>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::sim {

ClosedLoop::ClosedLoop(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant)
    : problem_(&problem),
      controller_(&controller),
      plant_(&plant),
      period_s_(problem.period_s),
      n_(problem.dof()),
      m_(problem.constraint_rows()),
      kin_(*problem.robot),
      drift_(problem),
      tip_volume_(problem.task_rows(), problem.dof()),
      tip_jacobian_(kinematics::Matrix6X::Zero(6, problem.dof())),
      command_(problem.dof()),
      orientation_(problem),
      rpy_d_(Eigen::Vector3d::Zero()),
      rpy_rate_(Eigen::Vector3d::Zero()),
      distances_(problem),
      u_prev_(Eigen::VectorXd::Zero(n_)),
      theta_meas_(Eigen::VectorXd::Zero(n_)),
      theta_true_(Eigen::VectorXd::Zero(n_)),
      theta_next_(Eigen::VectorXd::Zero(n_)),
      velocity_(Eigen::VectorXd::Zero(n_)),
      vd_work_(Eigen::VectorXd::Zero(std::max(m_, 1))),
      pd_(Eigen::Vector3d::Zero()),
      pd_dot_(Eigen::Vector3d::Zero()) {
  if (plant.dof() != n_)
    throw Error({"", 0, "plant"},
                "expected a plant of " + std::to_string(n_) + " joints, got " + std::to_string(plant.dof()));
  if (!(std::isfinite(period_s_) && period_s_ > 0.0))
    throw Error({"", 0, "period_s"}, "expected a period > 0 s, got " + std::to_string(period_s_));
  constrained_.reserve(problem.constraints.size());
  for (const auto& c : problem.constraints)
    constrained_.emplace_back(*problem.robot, problem.tip, c, problem.position_only);
  if (problem.remote_centre) rcm_rows_.emplace(*problem.robot, *problem.remote_centre);
}

Log ClosedLoop::start(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s) {
  plant_->reset(theta0_rad);
  controller_->reset();
  u_prev_.setZero();
  drift_.reset();
  orientation_.reset();
  Log log(row_count(duration_s, period_s_), n_, m_, rcm_rows_.has_value());
  if (!problem_->position_only) {
    log.rpy_d_rad.setZero(3, log.rows());
    log.rpy_e_rad.setZero(3, log.rows());
    log.e_rpy_rad.setZero(3, log.rows());
    log.angle_error_rad.setZero(log.rows());
  }
  const task::ObstacleSet& obstacles = problem_->obstacles;
  log.distance_m.setZero(obstacles.pairs(), log.rows());
  for (int k = 0; k < obstacles.pairs(); ++k) log.distance_names.push_back(obstacles.pair_name(k));
  log.min_distance_m = obstacles.min_distance_m;
  log.label = controller_->name();
  log.controller = controller_->name();
  log.plant = plant_->name();
  log.period_s = period_s_;
  const model::Robot& robot = *problem_->robot;
  log.joint_names = robot.joint_names();
  log.velocity_max = robot.limits().velocity_max;
  return log;
}

void ClosedLoop::compute_constraint_velocity(const kinematics::Workspace& kin, const Eigen::VectorXd& joint_velocity,
                                             Eigen::Ref<Eigen::VectorXd> out) noexcept {
  // D V_c = A theta'_1..b per constraint (eq 2.43), stacked.
  int row = 0;
  for (auto& c : constrained_) {
    c.compute(kin, false);
    out.segment(row, c.m()).noalias() = c.constraint_rows() * joint_velocity.head(c.b());
    row += c.m();
  }
}

void ClosedLoop::compute_indexes(const kinematics::Workspace& kin, double& w_b, double& w_r) noexcept {
  if (constrained_.empty()) {
    // No constraint: J_r = S J_e (eq 2.69 with m = 0), and w_b is reported as the same index.
    kinematics::point_jacobian(*problem_->robot, kin, problem_->tip, tip_jacobian_);
    w_r = tip_volume_.compute(tip_jacobian_.topRows(problem_->task_rows()), false);
    w_b = w_r;
    return;
  }
  constrained_.front().compute(kin, false);
  w_b = constrained_.front().w_b();  // eq 2.68
  w_r = constrained_.front().w_r();  // eq 2.69
}

void ClosedLoop::step(Log& log, int row) noexcept {
  const model::Robot& robot = *problem_->robot;
  const model::PointOnLink& tip = problem_->tip;
  const double T = period_s_;
  const double t = row * T;

  theta_meas_ = plant_->measured_theta();
  theta_true_ = plant_->true_theta();
  const Eigen::Vector3d tip_offset = plant_->tip_offset_m();
  controller_->step(theta_meas_, t, u_prev_, command_);
  const Eigen::VectorXd& u = command_.u;

  // What the controller sees: the model at measured theta; the constraint velocity its command asks for.
  kinematics::compute_forward(robot, theta_meas_, kin_);
  log.pm_m.col(row) = kinematics::point_position_m(kin_, tip);
  if (!problem_->position_only)  // phi_d(t); a held orientation is latched from the measured start, as the controllers do
    orientation_.desired(t, kinematics::rpy_from_rotation(kinematics::point_rotation(kin_, tip)), rpy_d_, rpy_rate_);
  if (m_ > 0) compute_constraint_velocity(kin_, u, log.vc.col(row));
  const bool exact_measurement = theta_true_ == theta_meas_;
  if (!exact_measurement) kinematics::compute_forward(robot, theta_true_, kin_);
  // The arm: model tip at true theta plus its accuracy offset; e = p_d - p_e (eq 2.32).
  problem_->trajectory->evaluate(t, pd_, pd_dot_);
  log.pd_m.col(row) = pd_;
  log.pe_m.col(row) = kinematics::point_position_m(kin_, tip) + tip_offset;
  log.e_m.col(row) = pd_ - log.pe_m.col(row);
  log.d_m.col(row) = tip_offset;
  if (m_ > 0) {  // at the true angles
    drift_.update(kin_, t);
    log.drift.col(row) = drift_.drift();
  }
  if (rcm_rows_) {
    rcm_rows_->compute(kin_, false);
    log.rcm_error_m[row] = rcm_rows_->segment_distance_m();
  }
  if (!problem_->position_only) {
    const Eigen::Vector3d rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(kin_, tip));
    log.rpy_d_rad.col(row) = rpy_d_;
    log.rpy_e_rad.col(row) = rpy;
    for (int i = 0; i < 3; ++i) log.e_rpy_rad(i, row) = control::wrap_angle(rpy_d_[i] - rpy[i]);
    log.angle_error_rad[row] = control::rotation_angle_between(rpy_d_, rpy);
  }
  if (distances_.pairs() > 0) {  // at true theta
    distances_.compute(kin_, false);
    log.distance_m.col(row) = distances_.distances();
  }
  if (exact_measurement && !constrained_.empty()) {  // computed at these angles for vc just above
    log.w_b[row] = constrained_.front().w_b();       // eq 2.68
    log.w_r[row] = constrained_.front().w_r();       // eq 2.69
  } else {
    compute_indexes(kin_, log.w_b[row], log.w_r[row]);
  }

  if (m_ > 0) {
    // End of the period as the controller predicts it: theta + u T.
    theta_next_ = theta_meas_ + T * u;
    kinematics::compute_forward(robot, theta_next_, kin_);
    compute_constraint_velocity(kin_, u, log.vc_end.col(row));
    int offset = 0;
    for (const auto& c : problem_->constraints) {
      c.vd.evaluate(t, vd_work_.head(c.rows()));
      log.vd.col(row).segment(offset, c.rows()) = vd_work_.head(c.rows());
      offset += c.rows();
    }
  }

  plant_->apply(u, T);

  if (m_ > 0) {
    // What the arm did: its mean joint velocity over the period, at the mid configuration.
    const Eigen::VectorXd& theta_after = plant_->true_theta();
    velocity_ = (theta_after - theta_true_) / T;
    theta_next_ = 0.5 * (theta_true_ + theta_after);
    kinematics::compute_forward(robot, theta_next_, kin_);
    compute_constraint_velocity(kin_, velocity_, log.vc_plant.col(row));
  }

  const model::JointLimits& limits = robot.limits();
  double margin = INFINITY;
  for (int i = 0; i < n_; ++i)
    margin = std::min({margin, theta_true_[i] - limits.position_lower[i], limits.position_upper[i] - theta_true_[i]});
  log.t_s[row] = t;
  log.theta_rad.col(row) = theta_true_;
  log.theta_meas_rad.col(row) = theta_meas_;
  log.u_radps.col(row) = u;
  const control::StepInfo& info = command_.info;
  log.status[static_cast<std::size_t>(row)] = info.status;
  log.iterations[row] = info.iterations;
  log.solve_us[row] = info.solve_us;
  log.tracking_residual_m[row] = info.tracking_residual_m;
  log.constraint_residual[row] = info.constraint_residual;
  log.guard_clipped[static_cast<std::size_t>(row)] = info.guard_clipped ? 1 : 0;
  log.min_joint_margin_rad[row] = margin;
  u_prev_ = u;
}

Log run(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant,
        const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s, const Progress& progress,
        const std::atomic<bool>* stop) {
  ClosedLoop loop(problem, controller, plant);
  Log log = loop.start(theta0_rad, duration_s);
  const int rows = log.rows();
  for (int row = 0; row < rows; ++row) {
    loop.step(log, row);
    if (progress) progress(row + 1, rows);
    if (stop && stop->load(std::memory_order_relaxed) && row + 1 < rows) {
      keep_rows(log, row + 1);
      break;
    }
  }
  return log;
}

}  // namespace holotrack::sim
