#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::sim {
namespace {

// The problem on the plant's own arm (the same tip, constraints, obstacles, trajectory), when it has one.
std::optional<task::TrackingProblem> arm_problem_of(const task::TrackingProblem& problem, const Plant& plant) {
  if (!plant.arm()) return std::nullopt;
  if (plant.arm()->dof() != problem.dof())
    throw Error({"", 0, "plant"}, "expected the plant's arm to have " + std::to_string(problem.dof()) +
                                      " joints, got " + std::to_string(plant.arm()->dof()));
  task::TrackingProblem arm = problem;
  arm.robot = plant.arm();
  return arm;
}

}  // namespace

ClosedLoop::ClosedLoop(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant)
    : problem_(&problem),
      controller_(&controller),
      plant_(&plant),
      period_s_(problem.period_s),
      n_(problem.dof()),
      m_(problem.constraint_rows()),
      arm_problem_(arm_problem_of(problem, plant)),
      arm_(arm_problem_ ? &*arm_problem_ : &problem),
      kin_(*problem.robot),
      drift_(*arm_),
      tip_volume_(problem.task_rows(), problem.dof()),
      tip_jacobian_(kinematics::Matrix6X::Zero(6, problem.dof())),
      command_(problem.dof()),
      orientation_(problem),
      rpy_d_(Eigen::Vector3d::Zero()),
      rpy_rate_(Eigen::Vector3d::Zero()),
      distances_(*arm_),
      row_(log_header(problem, 0.0)),
      u_prev_(Eigen::VectorXd::Zero(n_)),
      theta_next_(Eigen::VectorXd::Zero(n_)),
      velocity_(Eigen::VectorXd::Zero(n_)),
      vd_work_(Eigen::VectorXd::Zero(std::max(m_, 1))),
      tip_offset_m_(Eigen::Vector3d::Zero()),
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
  if (arm_problem_) {
    arm_constrained_.reserve(arm_->constraints.size());
    for (const auto& c : arm_->constraints)
      arm_constrained_.emplace_back(*arm_->robot, arm_->tip, c, arm_->position_only);
  }
  if (problem.remote_centre) rcm_rows_.emplace(*arm_->robot, *arm_->remote_centre);
}

LogHeader log_header(const task::TrackingProblem& problem, double duration_s) {
  LogHeader h;
  const std::int64_t rows = row_count_wide(duration_s, problem.period_s);
  if (rows > std::numeric_limits<int>::max())
    throw Error({"", 0, "duration_s"}, "expected at most " + std::to_string(std::numeric_limits<int>::max()) +
                                           " rows (duration_s / period_s + 1), got " + std::to_string(rows));
  h.rows = static_cast<int>(rows);
  h.period_s = problem.period_s;
  const model::Robot& robot = *problem.robot;
  h.joint_names = robot.joint_names();
  h.velocity_max = robot.limits().velocity_max;
  h.dof = problem.dof();
  h.constraint_rows = problem.constraint_rows();
  h.remote_centre = problem.remote_centre.has_value();
  h.orientation = !problem.position_only;
  const task::ObstacleSet& obstacles = problem.obstacles;
  for (int k = 0; k < obstacles.pairs(); ++k) h.distance_names.push_back(obstacles.pair_name(k));
  h.min_distance_m = obstacles.min_distance_m;
  return h;
}

LogHeader ClosedLoop::reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s) {
  LogHeader header = log_header(*problem_, duration_s);
  header.period_s = period_s_;
  header.label = controller_->name();
  header.controller = controller_->name();
  header.plant = plant_->name();
  plant_->reset(theta0_rad);
  controller_->reset();
  u_prev_.setZero();
  drift_.reset();
  orientation_.reset();
  return header;
}

Log ClosedLoop::start(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s) {
  return make_log(reset(theta0_rad, duration_s));
}

void ClosedLoop::compute_constraint_velocity(ConstrainedRows& rows, const kinematics::Workspace& kin,
                                             const Eigen::VectorXd& joint_velocity,
                                             Eigen::Ref<Eigen::VectorXd> out) noexcept {
  // D V_c = A theta'_1..b per constraint (eq 2.43), stacked.
  int row = 0;
  for (auto& c : rows) {
    c.compute(kin, false);
    out.segment(row, c.m()).noalias() = c.constraint_rows() * joint_velocity.head(c.b());
    row += c.m();
  }
}

// The arm's indexes at kin.
void ClosedLoop::compute_indexes(const kinematics::Workspace& kin, double& w_b, double& w_r) noexcept {
  ConstrainedRows& rows = arm_constrained();
  if (rows.empty()) {
    // No constraint: J_r = S J_e (eq 2.69 with m = 0), and w_b is reported as the same index.
    kinematics::point_jacobian(*arm_->robot, kin, arm_->tip, tip_jacobian_);
    w_r = tip_volume_.compute(tip_jacobian_.topRows(arm_->task_rows()), false);
    w_b = w_r;
    return;
  }
  rows.front().compute(kin, false);
  w_b = rows.front().w_b();  // eq 2.68
  w_r = rows.front().w_r();  // eq 2.69
}

// The plant's state at t_k: what the controller will see and what the arm is.
void ClosedLoop::measure(double t_s) noexcept {
  row_.t_s = t_s;
  row_.theta_meas_rad = plant_->measured_theta();
  row_.theta_rad = plant_->true_theta();
  tip_offset_m_ = plant_->tip_offset_m();
  exact_measurement_ = row_.theta_rad == row_.theta_meas_rad;
}

// The controller's step, and what the model says of it at the measured angles (kin_ is left there).
void ClosedLoop::command(double t_s) noexcept {
  const model::PointOnLink& tip = problem_->tip;
  controller_->step(row_.theta_meas_rad, t_s, u_prev_, command_);
  kinematics::compute_forward(*problem_->robot, row_.theta_meas_rad, kin_);
  row_.pm_m = kinematics::point_position_m(kin_, tip);
  if (!problem_
           ->position_only)  // phi_d(t); a held orientation is latched from the measured start, as the controllers do
    orientation_.desired(t_s, kinematics::rpy_from_rotation(kinematics::point_rotation(kin_, tip)), rpy_d_, rpy_rate_);
  if (m_ > 0) compute_constraint_velocity(constrained_, kin_, command_.u, row_.vc);
}

// The arm at the true angles: tip, error, drift, RCM, orientation, distances, indexes (of the plant's own arm
// when it has one).
void ClosedLoop::observe(double t_s) noexcept {
  const model::PointOnLink& tip = arm_->tip;
  if (arm_problem_ || !exact_measurement_) kinematics::compute_forward(*arm_->robot, row_.theta_rad, kin_);
  // The arm: its tip at true theta plus its accuracy offset; e = p_d - p_e (eq 2.32).
  problem_->trajectory->evaluate(t_s, pd_, pd_dot_);
  row_.pd_m = pd_;
  row_.pe_m = kinematics::point_position_m(kin_, tip) + tip_offset_m_;
  row_.e_m = pd_ - row_.pe_m;
  row_.d_m = tip_offset_m_;
  if (m_ > 0) {  // at the true angles
    drift_.update(kin_, t_s);
    row_.drift = drift_.drift();
  }
  if (rcm_rows_) {
    rcm_rows_->compute(kin_, false);
    row_.rcm_error_m = rcm_rows_->segment_distance_m();
  }
  if (!problem_->position_only) {
    const Eigen::Vector3d rpy = kinematics::rpy_from_rotation(kinematics::point_rotation(kin_, tip));
    row_.rpy_d_rad = rpy_d_;
    row_.rpy_e_rad = rpy;
    for (int i = 0; i < 3; ++i) row_.e_rpy_rad[i] = control::wrap_angle(rpy_d_[i] - rpy[i]);
    row_.angle_error_rad = control::rotation_angle_between(rpy_d_, rpy);
  }
  if (distances_.pairs() > 0) {  // at true theta
    distances_.compute(kin_, false);
    row_.distance_m = distances_.distances();
  }
  if (!arm_problem_ && exact_measurement_ && !constrained_.empty()) {  // computed at these angles in command()
    row_.w_b = constrained_.front().w_b();                             // eq 2.68
    row_.w_r = constrained_.front().w_r();                             // eq 2.69
  } else {
    compute_indexes(kin_, row_.w_b, row_.w_r);
  }
}

// End of the period as the controller predicts it, theta + u T, and the constraints' v_d(t_k).
void ClosedLoop::predict(double t_s) noexcept {
  if (m_ == 0) return;
  theta_next_ = row_.theta_meas_rad + period_s_ * command_.u;
  kinematics::compute_forward(*problem_->robot, theta_next_, kin_);
  compute_constraint_velocity(constrained_, kin_, command_.u, row_.vc_end);
  int offset = 0;
  for (const auto& c : problem_->constraints) {
    c.vd.evaluate(t_s, vd_work_.head(c.rows()));
    row_.vd.segment(offset, c.rows()) = vd_work_.head(c.rows());
    offset += c.rows();
  }
}

// The plant one period under u; what the arm did over it; the command and its step information.
void ClosedLoop::advance() noexcept {
  const Eigen::VectorXd& u = command_.u;
  plant_->apply(u, period_s_);
  const Eigen::VectorXd& theta_true = row_.theta_rad;
  if (m_ > 0) {
    // What the arm did: its mean joint velocity over the period, at the mid configuration, on the arm.
    const Eigen::VectorXd& theta_after = plant_->true_theta();
    velocity_ = (theta_after - theta_true) / period_s_;
    theta_next_ = 0.5 * (theta_true + theta_after);
    kinematics::compute_forward(*arm_->robot, theta_next_, kin_);
    compute_constraint_velocity(arm_constrained(), kin_, velocity_, row_.vc_plant);
  }
  const model::JointLimits& limits = problem_->robot->limits();
  double margin = INFINITY;
  for (int i = 0; i < n_; ++i)
    margin = std::min({margin, theta_true[i] - limits.position_lower[i], limits.position_upper[i] - theta_true[i]});
  row_.u_radps = u;
  const control::StepInfo& info = command_.info;
  row_.status = info.status;
  row_.iterations = info.iterations;
  row_.solve_us = info.solve_us;
  row_.tracking_residual_m = info.tracking_residual_m;
  row_.constraint_residual = info.constraint_residual;
  row_.guard_clipped = info.guard_clipped;
  row_.min_joint_margin_rad = margin;
  u_prev_ = u;
}

void ClosedLoop::step(int row) noexcept {
  const double t_s = row * period_s_;
  measure(t_s);
  command(t_s);
  observe(t_s);
  predict(t_s);
  advance();
}

void ClosedLoop::step(Log& log, int row) noexcept {
  step(row);
  write_row(row_, log, row);
}

Log run(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant,
        const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s, const Progress& progress,
        const std::atomic<bool>* stop) {
  LogRecorder recorder;
  run(problem, controller, plant, theta0_rad, duration_s, recorder, progress, stop);
  return std::move(recorder.log());
}

int run(const task::TrackingProblem& problem, control::Controller& controller, Plant& plant,
        const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, double duration_s, LogSink& sink, const Progress& progress,
        const std::atomic<bool>* stop) {
  ClosedLoop loop(problem, controller, plant);
  const LogHeader header = loop.reset(theta0_rad, duration_s);
  sink.begin(header);
  const int rows = header.rows;
  for (int row = 0; row < rows; ++row) {
    loop.step(row);
    sink.record(loop.row());
    if (progress) progress(row + 1, rows);
    if (stop && stop->load(std::memory_order_relaxed) && row + 1 < rows) {
      sink.end(row + 1, true);
      return row + 1;
    }
  }
  sink.end(rows, false);
  return rows;
}

}  // namespace holotrack::sim
