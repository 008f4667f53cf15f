#include "holotrack_ros/control_period.hpp"

#include <cmath>
#include <limits>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"

namespace holotrack::ros_nodes {

ControlPeriod::ControlPeriod(const task::TrackingProblem& problem, control::Controller& controller,
                             double watchdog_periods)
    : problem_(&problem),
      controller_(&controller),
      watchdog_s_(watchdog_periods * problem.period_s),
      kin_(*problem.robot),
      command_(problem.dof()),
      u_(Eigen::VectorXd::Zero(problem.dof())),
      u_prev_(Eigen::VectorXd::Zero(problem.dof())),
      pd_(Eigen::Vector3d::Zero()),
      pd_dot_(Eigen::Vector3d::Zero()),
      tip_error_m_(Eigen::Vector3d::Zero()) {
  if (!(watchdog_periods >= 1.0) || !std::isfinite(watchdog_periods))
    throw Error({"", 0, "watchdog_periods"},
                "expected a number of periods >= 1, got " + std::to_string(watchdog_periods));
}

void ControlPeriod::reset() noexcept {
  controller_->reset();
  u_.setZero();
  u_prev_.setZero();
  tip_error_m_.setZero();
  stopped_ = true;
}

const Eigen::VectorXd& ControlPeriod::step(const Eigen::Ref<const Eigen::VectorXd>& theta_rad, double state_age_s,
                                           double t_s) noexcept {
  stopped_ = !(state_age_s <= watchdog_s_);  // also NaN and infinity (no state yet)
  if (stopped_) {
    u_.setZero();
    u_prev_.setZero();
    tip_error_m_.setConstant(std::numeric_limits<double>::quiet_NaN());  // no state to measure it from
    return u_;
  }
  controller_->step(theta_rad, t_s, u_prev_, command_);
  u_ = command_.u;
  u_prev_ = u_;
  kinematics::compute_forward(*problem_->robot, theta_rad, kin_);
  problem_->trajectory->evaluate(t_s, pd_, pd_dot_);
  tip_error_m_ = pd_ - kinematics::point_position_m(kin_, problem_->tip);  // eq 2.32, as the controller sees it
  return u_;
}

}  // namespace holotrack::ros_nodes
