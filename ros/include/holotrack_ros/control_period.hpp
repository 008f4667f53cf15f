#pragma once
// One control period of the node, apart from ROS: the state the callbacks last copied, how old it is, and
// the controller. With a state fresher than watchdog_periods T the controller steps (Controller::step,
// allocation-free, guarded); with none, the command is zero velocity and the period counts as a watchdog
// stop. Also what the node reports: p_d(t) - FK(theta), the tip error the controller sees.
#include <Eigen/Core>

#include "holotrack/control/controller.hpp"
#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::ros_nodes {

class ControlPeriod {
 public:
  // problem and controller must outlive it; watchdog_periods >= 1. Allocates.
  ControlPeriod(const task::TrackingProblem& problem, control::Controller& controller, double watchdog_periods);

  void reset() noexcept;
  // The period at t_s (s since the first state) with theta measured state_age_s ago (infinity: none yet).
  // Returns the command (rad/s). No allocation, no throw.
  const Eigen::VectorXd& step(const Eigen::Ref<const Eigen::VectorXd>& theta_rad, double state_age_s,
                              double t_s) noexcept;

  bool stopped() const { return stopped_; }  // the last step was a watchdog stop
  const control::StepInfo& info() const { return command_.info; }
  const Eigen::Vector3d& tip_error_m() const { return tip_error_m_; }  // p_d(t) - FK(theta); NaN on a stop
  double watchdog_s() const { return watchdog_s_; }
  double period_s() const { return problem_->period_s; }

 private:
  const task::TrackingProblem* problem_;
  control::Controller* controller_;
  double watchdog_s_;
  kinematics::Workspace kin_;
  control::Command command_;
  Eigen::VectorXd u_, u_prev_;
  Eigen::Vector3d pd_, pd_dot_, tip_error_m_;
  bool stopped_ = true;
};

}  // namespace holotrack::ros_nodes
